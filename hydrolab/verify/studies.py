"""Convergence studies, one code path for every dimension: errors of a :class:`Case` at its
end time and rates fitted over refinements in space or in time.

The 1D cases are the layer of :mod:`hydrolab.verify.analytic` under a concentration or a
traction load, started from the exact series at τ1 = 0.02 (τ = D t / (S L²)) and stopped at
τ2 = 0.1: the step load at t = 0 is incompatible with c(L) = c_b and would hide the orders
behind its initial layer (see ``04_fe_1d``).  The manufactured cases are in
:mod:`hydrolab.verify.manufactured`.
"""
from __future__ import annotations

import warnings
from dataclasses import replace
from typing import Callable

import numpy as np

from ..fem.elements import ELEMENTS
from ..model import Material
from ..post import fit_rate, l2_error, l2_norm
from ..problem import Membrane, constant, layer
from ..solve import MonotonicityWarning, integrate, make_scheme
from . import analytic
from .cases import Case
from .manufactured import L as SIDE
from .manufactured import plane_case
from ..errors import InputError

LENGTH = 1e-3          # m
C_LOAD = 10.0          # mol/m³, the boundary concentration increment
TRACTION = -1e4        # Pa, a compression of 10 kPa on the total stress
TAU1, TAU2 = 0.02, 0.1
THEORY_TIME = {name: make_scheme(name).order for name in ("backward-euler", "crank-nicolson", "bdf2")}
LOADS = ("concentration", "traction")


def theory_space(element: str) -> float:
    """The element's theoretical L2 rate (order + 1)."""
    return ELEMENTS[element].rate


def _series(name: str, x, t, m: Material):
    if name == "concentration":
        return analytic.concentration_load(x, t, m, LENGTH, C_LOAD)
    return analytic.traction_load(x, t, m, LENGTH, TRACTION)


def series_case(name: str = "concentration", convention: str = "swelling", n_el: int = 16,
                element: str = "line2") -> Case:
    """The layer under ``name`` ("concentration" or "traction") started from its exact state
    at τ1 and compared at τ2."""
    if name not in LOADS:
        raise InputError(f"name = {name!r} is out of range: allowed one of {LOADS}")
    m = Material(convention=convention)
    scale = LENGTH**2 / m.effective_diffusivity()
    t1, t2 = TAU1 * scale, TAU2 * scale
    start = lambda x: _series(name, x, [t1], m)[0][:, 0]
    if name == "concentration":
        p = layer(m, LENGTH, n_el, element, c_b=C_LOAD, initial_c=start)
    else:
        p = layer(m, LENGTH, n_el, element, c_b=0.0, traction=constant(TRACTION), initial_c=start)

    def exact(field, t):
        def f(x):
            c, u = _series(name, np.ravel(x), [t], m)
            return (c if field == "c" else u).reshape(np.shape(x))
        return f
    return Case(p, t1, t2, exact, {"name": name})


def membrane_case(biot: float = 1.0, n_el: int = 16, element: str = "line2") -> Case:
    """The layer behind a skin of Biot number ``biot`` = h L / D at x = L (its bath at C_LOAD,
    the body otherwise closed: ``analytic.membrane_load``), from its exact state at τ1 to τ2."""
    m = Material()
    h = biot * m.D / LENGTH
    scale = LENGTH**2 / m.effective_diffusivity()
    t1, t2 = TAU1 * scale, TAU2 * scale
    start = lambda x: analytic.membrane_load(x, [t1], m, LENGTH, C_LOAD, h)[0][:, 0]
    base = layer(m, LENGTH, n_el, element, c_b=0.0, initial_c=start)
    p = replace(base, dirichlet=tuple(d for d in base.dirichlet if d.field != "c"),
                membranes=(Membrane("right", h, C_LOAD),))

    def exact(field, t):
        def f(x):
            c, u = analytic.membrane_load(np.ravel(x), [t], m, LENGTH, C_LOAD, h)
            return (c if field == "c" else u).reshape(np.shape(x))
        return f
    return Case(p, t1, t2, exact, {"biot": biot})


def errors(case: Case, n_steps: int, scheme: str = "bdf2", capacity: str = "consistent",
           fields=("u", "c")) -> dict:
    """Relative L2 errors {field: error} at t2 after ``n_steps`` equal steps from t1 (smooth
    data: the monotonicity warning for small steps does not apply and is silenced)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MonotonicityWarning)
        *_, (t, s) = integrate(case.problem, np.linspace(case.t1, case.t2, n_steps + 1), scheme,
                               capacity=capacity)
    p = case.problem
    values = {"u": s.u, "c": s.c}
    return {f: l2_error(p, values[f], case.exact(f, t)) / l2_norm(p, case.exact(f, t)) for f in fields}


def spatial_study(make: Callable[[int], Case], sizes, length: float, n_steps: int,
                  scheme: str = "bdf2") -> dict:
    """Errors and fitted rates over mesh refinement: ``make(n)`` is the case on n cells per
    side (h = length/n), run with ``n_steps`` steps of ``scheme`` (time error kept below)."""
    out = {"h": [length / n for n in sizes], "err_u": [], "err_c": []}
    for n in sizes:
        e = errors(make(n), n_steps, scheme)
        out["err_u"].append(e["u"]), out["err_c"].append(e["c"])
    out["rate_u"], out["rate_c"] = fit_rate(out["h"], out["err_u"]), fit_rate(out["h"], out["err_c"])
    return out


def time_study(case: Case, n_steps, scheme: str) -> dict:
    """Errors and fitted rates over time-step refinement of one case."""
    out = {"dt": [(case.t2 - case.t1) / k for k in n_steps], "err_u": [], "err_c": []}
    for k in n_steps:
        e = errors(case, k, scheme)
        out["err_u"].append(e["u"]), out["err_c"].append(e["c"])
    out["rate_u"], out["rate_c"] = fit_rate(out["dt"], out["err_u"]), fit_rate(out["dt"], out["err_c"])
    return out


def layer_spatial_study(element: str, name: str = "concentration", convention: str = "swelling",
                        n_els=(4, 8, 16, 32), n_steps: int = 800) -> dict:
    """The 1D series over mesh refinement, BDF2 with ``n_steps`` steps."""
    return spatial_study(lambda n: series_case(name, convention, n, element), n_els, LENGTH, n_steps)


def layer_time_study(scheme: str, name: str = "concentration", convention: str = "swelling",
                     n_steps=(10, 20, 40, 80), n_el: int = 64) -> dict:
    """The 1D series over time-step refinement on a fine quadratic mesh."""
    return time_study(series_case(name, convention, n_el, "line3"), n_steps, scheme)


def table() -> list[tuple]:
    """Rows (study, variant, case, convention, measured rate, theory) of the 1D study."""
    rows = []
    for conv in ("swelling", "printed"):
        for name in LOADS:
            for el in ("line2", "line3"):
                s = layer_spatial_study(el, name, conv)
                rows += [("space L2(c)", el, name, conv, s["rate_c"], theory_space(el)),
                         ("space L2(u)", el, name, conv, s["rate_u"], theory_space(el))]
            for sch, p in THEORY_TIME.items():
                rows.append(("time L2(c)", sch, name, conv, layer_time_study(sch, name, conv)["rate_c"], p))
    return rows


def format_table(rows) -> str:
    head = f"{'study':<12} {'variant':<15} {'case':<14} {'convention':<10} {'rate':>6} {'theory':>6}"
    lines = [head, "-" * len(head)]
    lines += [f"{a:<12} {b:<15} {c:<14} {d:<10} {r:6.2f} {p:6.1f}" for a, b, c, d, r, p in rows]
    return "\n".join(lines)


def plane_spatial_study(element: str, convention: str = "swelling", plane: str = "strain",
                        sizes=None, n_steps: int | None = None, biot: float | None = None) -> dict:
    """The 2D manufactured solution over mesh refinement.  BDF2 with 200 steps (linear
    elements) or 400 (quadratic: at 200 steps the time error is 10–18 % of their finest c
    error, ~1.5e-5) keeps the time error below a tenth of the spatial one: at 400 steps it
    is at most 1.1 % of the 16 × 16 error of Q8, Q9 and T6 (measured against 3200 steps)."""

    quadratic = ELEMENTS[element].order == 2
    sizes = sizes or ((4, 8, 16) if quadratic else (8, 16, 32))
    n_steps = n_steps or (400 if quadratic else 200)
    return spatial_study(lambda n: plane_case(element, n, convention, plane, biot=biot), sizes,
                         SIDE, n_steps)


def plane_time_study(scheme: str, convention: str = "swelling", plane: str = "strain",
                     n_steps=(4, 8, 16, 32), element: str = "q9", n: int = 16) -> dict:
    """The 2D manufactured solution over time-step refinement on a fine Q9 mesh."""
    return time_study(plane_case(element, n, convention, plane), n_steps, scheme)
