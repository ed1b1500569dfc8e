"""Adaptive BDF2: tens of steps over five decades of time, at the error thousands of uniform
steps give; conservation holds with variable steps."""
import dataclasses

import numpy as np
import pytest

from hydrolab import Material
from hydrolab.verify import analytic
from hydrolab.solve import integrate_adaptive
from hydrolab.problem import Dirichlet, Piecewise, Traction
from hydrolab.fem.elements import get
from hydrolab.mesh import line
from hydrolab.post import ion_content, l2_error, l2_norm
from hydrolab.problem import Problem, layer
from hydrolab.solve import integrate

M = Material()
L, CB, T_END = 2e-3, 10.0, 1e5          # the paper's half thickness and its t = 100,000 s
OUTS = (1e2, 1e3, 1e4, 1e5)
P = layer(M, L, 32, "line3", c_b=CB)


def max_error(run):
    ex = lambda t: (lambda x: analytic.concentration_load(np.ravel(x), [t], M, L, CB)[0].reshape(np.shape(x)))
    errs = [l2_error(P, s.c, ex(t)) / l2_norm(P, ex(t))
            for t, s in run if np.any(np.isclose(t, OUTS, rtol=1e-9))]
    assert len(errs) == len(OUTS)
    return max(errs)


def test_tens_of_steps_where_uniform_steps_need_thousands():
    stats = {}
    err = max_error(integrate_adaptive(P, T_END, tol=1e-3, outputs=OUTS, stats=stats))
    n = stats["accepted"]
    assert n <= 150 and err <= 3e-3
    uniform = max_error(integrate(P, np.unique(np.concatenate([np.linspace(0, T_END, n + 1), OUTS])),
                                  "bdf2"))
    assert uniform >= 10 * err                 # the same number of uniform steps: far worse
    assert stats["factorizations"] < n          # step sizes on a ladder: factors reused


def test_error_follows_the_tolerance():
    errs = [max_error(integrate_adaptive(P, T_END, tol=tol, outputs=OUTS)) for tol in (1e-2, 1e-3, 1e-4)]
    assert errs[0] > errs[1] > errs[2]


def test_closed_layer_conserves_ions_with_variable_steps():
    el = get("line2")
    p = Problem(line(L, 20, 1), el, M, dirichlet=(Dirichlet("u", "left", 0.0),),
                tractions=(Traction("right", 0.0),),
                initial_c=Piecewise(breaks=(0.6 * L,), values=(0.0, 20.0)))
    q = [ion_content(p, s.u, s.c) for _, s in integrate_adaptive(p, T_END, tol=1e-4)]
    assert len(q) > 20 and np.max(np.abs(np.array(q) - q[0])) <= 1e-12 * abs(q[0])


@pytest.mark.parametrize("kw, name", [({"t_end": -1.0}, "t_end"), ({"tol": 2.0}, "tol"),
                                      ({"dt0": 2e5}, "dt0")])
def test_bad_input_is_refused(kw, name):
    args = {"t_end": T_END, **kw}
    with pytest.raises(ValueError, match=f"^{name} ="):
        next(integrate_adaptive(P, **args))


def test_a_late_step_load_restarts_the_history_and_converges_to_the_fixed_step_limit():
    """c_b jumps at t = 5000 s, late in the run: a step lands on the jump and the history
    restarts there (before, the rejections halved Δt until t + Δt == t and BDF2 divided by
    zero).  At t = 6000 s the tight-tolerance run agrees with the limit of fixed-step BDF2
    (first order across the smeared jump: Richardson 2·c(Δt/2) − c(Δt)) better than the finer
    fixed run itself, and tightening tol by 10 brings it closer."""
    import warnings

    from hydrolab.problem.timefunctions import step
    from hydrolab.solve import integrate
    p = layer(c_b=step(10.0, 5000.0), n_el=8)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")                    # the step load's monotonicity note
        fixed = {n: {t: s for t, s in integrate(p, np.linspace(0, 2e4, n), "bdf2")}[6000.0].c
                 for n in (4001, 8001)}
        runs = {tol: dict(integrate_adaptive(p, 2e4, tol=tol, outputs=[6000.0]))
                for tol in (1e-4, 1e-5)}
    assert all(5000.0 in r and 6000.0 in r for r in runs.values())
    limit = 2 * fixed[8001] - fixed[4001]
    gap = lambda c: np.abs(c - limit).max() / np.abs(limit).max()
    assert gap(runs[1e-5][6000.0].c) < gap(fixed[8001]) / 4
    assert gap(runs[1e-5][6000.0].c) < gap(runs[1e-4][6000.0].c) / 2


def test_steps_that_never_meet_the_tolerance_stop_with_a_message_not_a_division_by_zero(monkeypatch):
    import hydrolab.solve.adaptive as adaptive
    monkeypatch.setattr(adaptive, "_error", lambda *args: 1e9)       # every step rejected
    with pytest.raises(FloatingPointError, match=r"the step fell to .* without meeting tol"):
        list(integrate_adaptive(layer(c_b=10.0, n_el=4), 1e3, tol=1e-4))


def test_adaptive_steps_a_nonlinear_rung_with_its_own_model():
    """A "log-small-strain" layer at c_b = 120 mol/m³, where the rung and the linear model
    differ by 7 % of c: adaptive BDF2 at tol 1e-5 lands within 1 % of that difference of
    fixed-step BDF2 on the same rung (400 geometric steps), and closer at 1e-5 than at 1e-4
    (before, it stepped the linear model and was 7 % off)."""
    import dataclasses
    import warnings
    linear = layer(c_b=120.0, n_el=8)
    rung = dataclasses.replace(linear, model="log-small-strain")
    times = np.concatenate([[0.0], np.geomspace(0.01, 2e3, 400)])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")                    # the sudden load's monotonicity note
        fixed = {name: list(integrate(p, times, "bdf2"))[-1][1].c
                 for name, p in (("rung", rung), ("linear", linear))}
        adaptive = {tol: list(integrate_adaptive(rung, 2e3, tol=tol))[-1][1].c
                    for tol in (1e-4, 1e-5)}
    rel = lambda a, b: np.abs(a - b).max() / np.abs(b).max()
    models = rel(fixed["rung"], fixed["linear"])
    assert models > 0.05
    assert rel(adaptive[1e-5], fixed["rung"]) < 0.01 * models
    assert rel(adaptive[1e-5], fixed["rung"]) < rel(adaptive[1e-4], fixed["rung"])


def test_every_accepted_step_meets_the_tolerance_and_some_are_rejected():
    """The error estimate recomputed here from the accepted states alone (the predictor the
    quadratic through the three before, LTE ≈ (2/11)(y − y^P), per field over tol times the
    largest |u| and |c| seen before the step): at most 1 on every BDF2 step, and a first step
    too long for the tolerance is rejected rather than kept."""
    stats, tol = {}, 1e-4
    run = list(integrate_adaptive(P, T_END, tol=tol, dt0=50.0, stats=stats))
    t = np.array([s for s, _ in run])
    u = np.array([st.u.ravel() for _, st in run])
    c = np.array([st.c for _, st in run])
    worst = 0.0
    for k in range(3, t.size):                 # steps 1 and 2 are backward Euler
        basis = [np.prod([(t[k] - t[m]) / (t[j] - t[m]) for m in range(k - 3, k) if m != j])
                 for j in range(k - 3, k)]
        for y in (u, c):
            pred = sum(w * y[j] for w, j in zip(basis, range(k - 3, k)))
            scale = max(np.abs(y[:k]).max(), 1e-300)
            worst = max(worst, (2 / 11) * np.abs(y[k] - pred).max() / (tol * scale))
    assert stats["rejected"] >= 1 and t.size > 10
    assert worst <= 1 + 1e-6                   # round-off of the recomputation only


@pytest.mark.parametrize("jump", ["undrained", "smeared"])
def test_adaptive_meets_a_sudden_load_as_jump_says(jump):
    """A traction applied at t = 0+ on a drained layer: "undrained" yields at t = 0 the
    undrained response the fixed steps give (content kept, equilibrium under the load),
    "smeared" the drained start, its first step meeting the load."""
    from hydrolab.problem import step
    p = Problem(line(L, 8, 1), get("line2"), M,
                dirichlet=(Dirichlet("u", "left", 0.0), Dirichlet("c", "right", 0.0)),
                tractions=(Traction("right", step(-1e4)),))
    first = next(iter(integrate_adaptive(p, T_END, tol=1e-4, jump=jump)))[1]
    fixed = next(iter(integrate(p, [0.0, 1.0], jump=jump)))[1]
    assert np.allclose(first.u, fixed.u, rtol=1e-12, atol=0) and np.allclose(first.c, fixed.c, rtol=1e-12, atol=0)
    assert (np.abs(first.c).max() > 0) == (jump == "undrained")   # undrained: c moves at once


def test_adaptive_refuses_an_unknown_jump():
    with pytest.raises(ValueError, match="jump = 'sudden' is out of range"):
        next(iter(integrate_adaptive(P, T_END, jump="sudden")))


@pytest.mark.parametrize("kind", ["plate", "u", "pressure"])
def test_a_late_mechanical_step_restarts_the_history_too(kind):
    """A plate's force, a prescribed displacement or a pressure jumping at t = 5000 s: a step
    lands on the jump and the history restarts (before, only concentrations, tractions and
    fluxes did, and the steps fell to nothing there); at 6000 s the run agrees with the
    Richardson limit of fixed-step BDF2 better than the finer fixed run does."""
    import warnings

    from hydrolab.problem import Pressure, RigidPlate, step
    from hydrolab.solve import integrate
    drained = (Dirichlet("c", "right" if kind != "pressure" else "top", 0.0),)
    if kind == "pressure":
        from hydrolab.mesh import rectangle
        p = Problem(rectangle(L, L, 2, 2), get("q4"), M, plane="strain",
                    dirichlet=(Dirichlet("ux", "left", 0.0), Dirichlet("uy", "bottom", 0.0)) + drained,
                    pressures=(Pressure("top", step(1e4, 5000.0)),))
    else:
        extra = {"plates": (RigidPlate("right", "u", step(-1e4, 5000.0)),)} if kind == "plate" else {}
        held = (Dirichlet("u", "right", step(-1e-6, 5000.0)),) if kind == "u" else ()
        p = Problem(line(L, 8), get("line2"), M, dirichlet=(Dirichlet("u", "left", 0.0),) + drained + held,
                    **extra)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fixed = {n: {t: s for t, s in integrate(p, np.linspace(0, 2e4, n), "bdf2")}[6000.0].c
                 for n in (4001, 8001)}
        run = dict(integrate_adaptive(p, 2e4, tol=1e-5, outputs=[6000.0]))
    assert 5000.0 in run and 6000.0 in run
    limit = 2 * fixed[8001] - fixed[4001]
    gap = lambda c: np.abs(c - limit).max() / np.abs(limit).max()
    assert gap(run[6000.0].c) < gap(fixed[8001])


def test_a_tiny_first_step_at_finite_strain_converges_and_failures_name_their_step():
    """The adaptive first step (t_end·1e-7) under a concentration ramp moves u by ~1e-11 m:
    Newton's update is measured against the free-swelling displacement of c0 (as δc against
    c0), so the step converges instead of stalling at δu/u ~ 1e-10 of round-off.  A step
    that fails is named by its number, not as the undrained response (there is none)."""
    from hydrolab.problem import ramp
    from hydrolab.solve import Newton, NewtonError
    p = dataclasses.replace(layer(c_b=ramp(20.0, duration=50.0), n_el=4), model="finite-strain")
    log = []
    run = list(integrate_adaptive(p, 100.0, tol=1e-3, log=log))
    assert run[-1][0] == pytest.approx(100.0) and max(r["iterations"] for r in log) <= 5
    assert abs(run[1][1].u).max() < 1e-9                        # the tiny first step
    with pytest.raises(NewtonError, match=r"^step \d+ \(t = "):
        list(integrate_adaptive(p, 100.0, newton=Newton(max_iter=1)))
