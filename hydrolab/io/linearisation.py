"""How far a scene leaves the linear theory: its linearisation measures, before a run (from
the data) and after it (from the states), read against the validity map.

The measures are max|c|/c0 (the logarithm's linearisation) and max|ε_v| (the small-strain
kinematics); :func:`hydrolab.post.validity.estimate` turns them into the linear model's
estimated difference from rung 1 of the model ladder.  Above :data:`WARN_ABOVE` a scene that
runs the linear model is warned (:class:`LinearisationWarning`) and told which rung serves.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..problem.ladder import ExcessContent
from ..problem.timefunctions import bounds
from ..post.validity import estimate

WARN_ABOVE = 0.05
RUNG1, RUNG2 = "log-small-strain", "finite-strain"
NAMES = {RUNG1: "rung 1, the logarithmic potential at small strain", RUNG2: "rung 2, finite strain"}


@dataclass(frozen=True)
class Measures:
    """max|c|/c0, max|ε_v|, how they were found ("before": from the data; "after": from the
    states), and the estimates read from the map with the family each came from: the linear
    model against rung 1 (``error``) and, where rung 2 exists (1D, plane strain, a body of
    revolution), against rung 2 (``error2``) and rung 1 against rung 2 (``error12``; None in
    plane stress, where rung 2 is refused)."""

    c_ratio: float
    ev: float
    when: str
    error: float
    family: str
    error2: float | None = None
    error12: float | None = None

    def __str__(self) -> str:
        how = "estimated from the loads" if self.when == "before" else "over the run"
        text = (f"linearisation {self.when} the run ({how}): max|c|/c0 = {self.c_ratio:.3g}, "
                f"max|ε_v| = {self.ev:.3g}; the linear model's estimated difference from rung 1 "
                f"({RUNG1}): {self.error:.1%}")
        if self.error2 is not None:
            text += f", from rung 2 ({RUNG2}): {self.error2:.1%}; rung 1 from rung 2: {self.error12:.1%}"
        return text + f" (read from the validity map's {self.family} family)"


def measured(problem, c_ratio: float, ev: float, when: str) -> Measures:
    """:class:`Measures` of ``problem`` from max|c|/c0 = ``c_ratio`` and max|ε_v| = ``ev``,
    with the map's estimates; the volume strain the concentration alone would cause,
    RT max|c|/M (M the case's modulus), is not read as a mechanical load."""
    m = problem.material
    modulus, _ = problem.case.continuum_modulus(m)
    args = (c_ratio, ev, m.RT * c_ratio * m.c0 / modulus, problem.mesh.dim)
    error, family = estimate(*args)
    if problem.case.plane_stress:
        return Measures(float(c_ratio), float(ev), when, error, family)
    return Measures(float(c_ratio), float(ev), when, error, family,
                    estimate(*args, pair="rung2")[0], estimate(*args, pair="rung1-rung2")[0])


def before(problem) -> Measures:
    """From the data: the largest |c| prescribed or given initially, and the volume strain
    a drained body would take under it and the largest traction, (RT max|c| + max|t|)/M, M the
    modulus of the constitutive case (λ+2μ in 1D, λ+μ plane strain, K plane stress)."""
    m = problem.material
    values = [abs(v) for d in problem.dirichlet if d.field == "c" for v in (bounds(d.value) or ())]
    values.append(float(np.abs(problem.initial_concentration()).max()))
    traction = [abs(v) for t in problem.tractions for comp in t.components()
                for v in (bounds(comp) or ())]
    c_max = max(values)
    modulus, _ = problem.case.continuum_modulus(m)
    ev = (m.RT * c_max + max(traction, default=0.0)) / modulus
    return measured(problem, c_max / m.c0, ev, "before")


class Tracker:
    """max|c| and max|ε_v| at the quadrature points over the states it is shown."""

    def __init__(self, problem):
        self.problem, self.excess = problem, ExcessContent(problem)
        self.c_max = self.ev_max = 0.0

    def see(self, y: np.ndarray) -> None:
        c_q, ev_q = self.excess.at_points(y)
        self.c_max = max(self.c_max, float(np.abs(c_q).max()))
        self.ev_max = max(self.ev_max, float(np.abs(ev_q).max()))

    def after(self) -> Measures:
        return measured(self.problem, self.c_max / self.problem.material.c0, self.ev_max, "after")


def _ladder(measures: Measures) -> tuple[list, dict]:
    """The rungs a scene can run, lowest first (rung 2 but in plane stress), and each rung's
    estimated difference from the richest of them."""
    if measures.error2 is None:
        return ["linear", RUNG1], {"linear": measures.error, RUNG1: 0.0}
    return ["linear", RUNG1, RUNG2], {"linear": measures.error2, RUNG1: measures.error12, RUNG2: 0.0}


def serving(problem, measures: Measures) -> str | None:
    """The lowest rung whose estimated difference from the richest one available is at most
    :data:`WARN_ABOVE`, if it is above ``problem``'s model; else None (the model serves)."""
    ladder, off = _ladder(measures)
    needed = next(m for m in ladder if off[m] <= WARN_ABOVE)
    return needed if ladder.index(needed) > ladder.index(problem.model) else None


def advice(problem, measures: Measures) -> str | None:
    """What to tell a user whose ``problem``'s model is estimated above :data:`WARN_ABOVE`
    from the richest rung, and which model would serve; or None."""
    needed = serving(problem, measures)
    if needed is None:
        return None
    ladder, off = _ladder(measures)
    who = {"linear": "the linear model", RUNG1: "rung 1"}[problem.model]
    return (f"{who}'s estimated difference from {NAMES[ladder[-1]].split(',')[0]} is "
            f"{off[problem.model]:.1%} (above {WARN_ABOVE:.0%}, {measures.when} the run): "
            f"model = {needed!r} ({NAMES[needed]}) would serve")
