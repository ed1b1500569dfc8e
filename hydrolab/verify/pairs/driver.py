"""Run one configuration and judge it: refused with a message naming both parts, or verified
(the state and the output within :data:`~hydrolab.verify.pairs.checks.TOLERANCE`)."""
from __future__ import annotations

import re
import time
import warnings
from dataclasses import dataclass

from ...errors import InputError
from ...solve import MonotonicityWarning
import numpy as np

from ...post import interpolate
from . import checks, scenario
from .scene import SOURCE, probe_points, scene_of
from .axes import expected_words, refusals_of


@dataclass(frozen=True)
class Outcome:
    """``status`` "verified" (``error`` the worst relative error) or "refused" (``message``);
    ``seconds`` of wall time."""

    status: str
    error: float
    message: str
    seconds: float


def _swept(config: dict, sweep_point) -> dict:
    if sweep_point is None:
        raise AssertionError(f"{config}: a sweep configuration needs sweep_point")
    return sweep_point(scene_of(config), SOURCE, config["output"])


def sweep_error(problem, states, swept: dict) -> float:
    """The sweep's probe histories against the direct run's (relative to each history's
    largest value): two paths, the scene reader and the sweep's task against the Python API."""
    pts = probe_points("1d" if problem.mesh.dim == 1 else problem.plane)
    worst = 0.0
    for field in ("c", "u"):
        direct = np.array([interpolate(problem.mesh, problem.element,
                                       (s.c if field == "c" else s.u.reshape(problem.mesh.n_nodes, -1)),
                                       pts) for _, s in states])
        if field == "u":
            direct = direct.reshape(len(states), len(pts), -1)[..., -1]
        for k in range(len(pts)):
            got = np.asarray(swept[f"p{k}_{field}"])
            scale = max(np.abs(direct[:, k]).max(), 1e-300)
            worst = max(worst, float(np.abs(got - direct[:, k]).max() / scale) if got.shape == direct[:, k].shape
                        else np.inf)
    return worst


def _mean_of_last_two(states):
    """The literal Eq. (38) with θ = 1/2 on the equilibrium row keeps an undamped (−1)ⁿ mode
    after a mechanical load changes (u_{n+1} + u_n = 2 u*): the mean of two consecutive
    states is the stationary one, the modes that diffusion damps gone."""
    from ...solve import State
    (_, a), (t, b) = states[-2], states[-1]
    return t, State(0.5 * (a.u + b.u), 0.5 * (a.c + b.c))


def judge(config: dict, sweep_point=None) -> Outcome:
    """Run ``config`` and judge it; raises AssertionError when the code does not do what the
    axes say (accepts a refused pair, refuses an accepted one, or misses the tolerance).

    With ``sweep`` "sweep" the configuration is also run as a sweep runs it: its scene's
    tables (:func:`~hydrolab.verify.pairs.scene.scene_of`) through ``sweep_point(tables,
    source, output)`` (the sweep layer's, given by the caller: this layer cannot import it),
    which returns {"p0_c": history (nt,), ...} of the two probes or raises the refusal; those
    histories must equal the direct run's at the probes."""
    start = time.perf_counter()
    expected = refusals_of(config)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", MonotonicityWarning)   # the bound is not the check
            swept = _swept(config, sweep_point) if config["sweep"] == "sweep" else None
            problem, states = scenario.run(config)
            error = sweep_error(problem, states, swept) if swept is not None else 0.0
            judged = states
            if config["scheme"].startswith("paper-") and config["load"] != "flux":
                judged = states[:-1] + [_mean_of_last_two(states)]
            if config["scheme"] == "paper-printed":          # as printed: anti-diffusive
                error = max(error, checks.printed_error(config, problem, states))
            elif config["load"] == "flux":
                error = max(error, checks.flux_balance_error(problem, states))
            else:
                error = max(error, checks.state_error(config, problem, *judged[-1]))
            error = max(error, checks.output_error(config, problem, judged, raw=states))
    except InputError as err:
        if not expected:
            raise AssertionError(f"{config}: refused, though no refusal applies: {err}") from err
        if not any(all(re.search(w, str(err)) for w in expected_words(r, config)) for r in expected):
            raise AssertionError(f"{config}: the message does not name both parts "
                                 f"({[r.why for r in expected]}): {err}") from err
        return Outcome("refused", 0.0, str(err), time.perf_counter() - start)
    if expected:
        raise AssertionError(f"{config}: accepted, though {expected[0].why}")
    if not error <= checks.TOLERANCE:
        raise AssertionError(f"{config}: relative error {error:.3g} > {checks.TOLERANCE:g}")
    return Outcome("verified", error, "", time.perf_counter() - start)


__all__ = ["Outcome", "judge"]
