"""The 1D verification study: convergence in space and time against the exact series.

``python -m hydrolab.verify --out out`` (what ``make demo`` runs) prints the table and writes
the figures.  The tests call the same functions and assert the rates that theory predicts.

Both studies start at τ1 = 0.02 (τ = D t / (S L²)) from the exact series and stop at τ2 = 0.1:
the step load at t = 0 is incompatible with c(L) = c_b and would hide the orders behind its
initial layer (see ``04_fe_1d``).
"""
from __future__ import annotations

import argparse
import warnings
from dataclasses import dataclass

import numpy as np

from . import _generated_mms_line as mms_line
from . import analytic
from .boundary import Dirichlet, Field, Flux, Traction, constant
from .bounds import MonotonicityWarning
from .elements import line as line_elements
from .material import Material
from .mesh import line
from .post import fit_rate, l2_error, l2_norm
from .problem import Problem, layer
from .timestepping import integrate

LENGTH = 1e-3          # m
C_LOAD = 10.0          # mol/m³, the boundary concentration increment
TRACTION = -1e4        # Pa, a compression of 10 kPa on the total stress
TAU1, TAU2 = 0.02, 0.1


@dataclass(frozen=True)
class Case:
    """A verification case: the problem on a mesh and its exact c(x, t), u(x, t)."""

    name: str
    problem: Problem
    t1: float
    t2: float

    def exact(self, field: str, t: float):
        """x ↦ the exact c (mol/m³) or u (m) at time t, for x of any shape."""
        def f(x):
            c, u = _EXACT[self.name](np.ravel(x), [t], self.problem.material)
            return (c if field == "c" else u).reshape(np.shape(x))
        return f


_EXACT = {
    "concentration": lambda x, t, m: analytic.concentration_load(x, t, m, LENGTH, C_LOAD),
    "traction": lambda x, t, m: analytic.traction_load(x, t, m, LENGTH, TRACTION),
}


def make_case(name: str = "concentration", convention: str = "swelling", n_el: int = 16,
              element: str = "line2") -> Case:
    """The layer of :mod:`hydrolab.analytic` started from its exact state at τ1."""
    m = Material(convention=convention)
    scale = LENGTH**2 / m.effective_diffusivity()
    t1, t2 = TAU1 * scale, TAU2 * scale
    start = lambda x: _EXACT[name](x, [t1], m)[0][:, 0]
    if name == "concentration":
        p = layer(m, LENGTH, n_el, element, c_b=C_LOAD, initial_c=start)
    else:
        p = layer(m, LENGTH, n_el, element, c_b=0.0, traction=constant(TRACTION), initial_c=start)
    return Case(name, p, t1, t2)


def errors(case: Case, n_steps: int, scheme: str = "bdf2", capacity: str = "consistent"):
    """Relative L2 errors of c and u at τ2 after ``n_steps`` equal steps from τ1 (smooth
    data: the monotonicity warning for small steps does not apply and is silenced)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MonotonicityWarning)
        *_, (t, s) = integrate(case.problem, np.linspace(case.t1, case.t2, n_steps + 1), scheme,
                               capacity=capacity)
    mesh, el = case.problem.mesh, case.problem.element
    rel = lambda v, f: l2_error(mesh, el, v, case.exact(f, t)) / l2_norm(mesh, el, case.exact(f, t))
    return rel(s.c, "c"), rel(s.u, "u")


def spatial_study(element: str, name: str = "concentration", convention: str = "swelling",
                  n_els=(4, 8, 16, 32), n_steps: int = 800) -> dict:
    """Errors and fitted rates over mesh refinement; time error kept far below (BDF2)."""
    h, ec, eu = [], [], []
    for n in n_els:
        e = errors(make_case(name, convention, n, element), n_steps)
        h.append(LENGTH / n), ec.append(e[0]), eu.append(e[1])
    return {"h": h, "err_c": ec, "err_u": eu, "rate_c": fit_rate(h, ec), "rate_u": fit_rate(h, eu)}


def time_study(scheme: str, name: str = "concentration", convention: str = "swelling",
               n_steps=(10, 20, 40, 80), n_el: int = 64) -> dict:
    """Errors and fitted rate over time-step refinement on a fine quadratic mesh."""
    case = make_case(name, convention, n_el, "line3")
    dt, ec = [], []
    for n in n_steps:
        dt.append((case.t2 - case.t1) / n), ec.append(errors(case, n, scheme)[0])
    return {"dt": dt, "err_c": ec, "rate_c": fit_rate(dt, ec)}


def manufactured(element: str = "line3", n_el: int = 4, convention: str = "swelling",
                 smooth: bool = True, material: Material | None = None) -> tuple[Problem, dict]:
    """The 1D manufactured problem (``hydrolab/derive/manufactured_line.py``) on ``n_el``
    elements, and its parameters.  Its fields lie in the element's space at every time, so
    the error is the time scheme's alone; ``smooth=False`` makes them linear in t (every
    scheme then reproduces them to round-off).  T = 0.05 L²/D, so Δt D/h² spans 0.1–1."""
    m = material or Material(convention=convention)
    el = line_elements.get(element)
    prm = dict(L=LENGTH, T=0.05 * LENGTH**2 / m.D, U=1e-6, C=C_LOAD, K=1.0 if smooth else 0.0,
               Q=1.0 if el.order == 2 else 0.0, E=m.E, nu=m.nu, c0=m.c0, RT=m.RT, chi=m.chi, D=m.D)
    field = lambda name: Field(lambda p, t: getattr(mms_line, name)(p[:, 0], t, **prm))
    p = Problem(line(LENGTH, n_el, el.order), el, m,
                dirichlet=(Dirichlet("u", "left", 0.0), Dirichlet("c", "right", field("c"))),
                tractions=(Traction("right", field("traction")),),
                fluxes=(Flux("left", field("left_flux")),),
                initial_c=lambda x: mms_line.c(x, 0.0, **prm),
                body_force=field("body_force"), source=field("source"))
    return p, prm


def manufactured_errors(problem: Problem, prm: dict, times, scheme: str, at: str = "all",
                        **options) -> tuple[float, float]:
    """Nodal error of u and of c, each relative to the field's largest value, for
    ``integrate(problem, times, scheme, **options)``: the largest over ``times`` (``at="all"``)
    or at the last time (``at="end"``, the global error whose order the schemes promise)."""
    x = problem.mesh.nodes[:, 0]
    eu = ec = 0.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MonotonicityWarning)
        for t, s in integrate(problem, times, scheme, **options):
            u, c = mms_line.u(x, t, **prm), mms_line.c(x, t, **prm)
            now = (np.abs(s.u - u).max() / np.abs(u).max(), np.abs(s.c - c).max() / np.abs(c).max())
            eu, ec = (max(eu, now[0]), max(ec, now[1])) if at == "all" else now
    return eu, ec


THEORY_SPACE = {"line2": 2.0, "line3": 3.0}
THEORY_TIME = {"backward-euler": 1.0, "crank-nicolson": 2.0, "bdf2": 2.0}


def table() -> list[tuple]:
    """Rows (study, variant, case, convention, measured rate, theory)."""
    rows = []
    for conv in ("swelling", "printed"):
        for name in ("concentration", "traction"):
            for el, p in THEORY_SPACE.items():
                s = spatial_study(el, name, conv)
                rows += [("space L2(c)", el, name, conv, s["rate_c"], p),
                         ("space L2(u)", el, name, conv, s["rate_u"], p)]
            for sch, p in THEORY_TIME.items():
                rows.append(("time L2(c)", sch, name, conv, time_study(sch, name, conv)["rate_c"], p))
    return rows


def format_table(rows) -> str:
    head = f"{'study':<12} {'variant':<15} {'case':<14} {'convention':<10} {'rate':>6} {'theory':>6}"
    lines = [head, "-" * len(head)]
    lines += [f"{a:<12} {b:<15} {c:<14} {d:<10} {r:6.2f} {p:6.1f}" for a, b, c, d, r, p in rows]
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out", help="folder for the figures (created)")
    args = parser.parse_args(argv)
    import matplotlib
    matplotlib.use("Agg")
    rows = table()
    print(format_table(rows))
    from .figures import write_verification_figures
    for path in write_verification_figures(args.out):
        print(f"wrote {path}")
    bad = [r for r in rows if abs(r[4] - r[5]) > 0.15]
    print(f"{len(rows) - len(bad)} of {len(rows)} rates within 0.15 of theory")
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())
