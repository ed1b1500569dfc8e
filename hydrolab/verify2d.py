"""2D verification: the manufactured solution and the rollers plate against the 1D model.

The manufactured solution (``hydrolab/derive/manufactured.py``, generated into
``hydrolab/_generated_mms.py``) is run from its exact state at t = 0 to T_END on a square of
side L; errors are relative L2 norms at T_END.  Its data are derived from the 3D law and the
material's own constants (E, ν, c0, RT, χ, D) alone, independently of the plane models of
:mod:`hydrolab.plate` (λ*, β, the capacity factor), which the rates therefore test too.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from . import _generated_mms as mms
from .boundary import Dirichlet, Field
from .bounds import MonotonicityWarning
from .elements.plane import get
from .material import Material
from .mesh2d import rectangle
from .plate import PLANES, PlateProblem, flux, traction
from .post import fit_rate
from .post2d import l2_error
from .timestepping import integrate
from .verify import THEORY_TIME  # noqa: F401  (the same orders in 2D)

L = 1e-3                 # m
U_AMP, C_AMP = 1e-5, 10.0
THEORY_SPACE = {"q4": 2.0, "t3": 2.0, "q9": 3.0, "t6": 3.0}


@dataclass(frozen=True)
class Manufactured:
    """The manufactured problem on one mesh, with its exact fields."""

    problem: PlateProblem
    params: dict
    t_end: float

    def exact(self, name: str, t: float):
        """points (n, 2) -> exact ``name`` ("ux", "uy", "c", "u" as (n, 2)) at time t."""
        if name == "u":
            return lambda p: np.column_stack([self.exact("ux", t)(p), self.exact("uy", t)(p)])
        fn = getattr(mms, name)
        return lambda p: fn(p[:, 0], p[:, 1], t, **self.params)


def _params(m: Material) -> dict:
    """Keyword arguments of the generated functions: the solution's scales and the
    material's own constants, nothing derived by the code under test."""
    return dict(L=L, T=0.05 * L**2 / m.D, U=U_AMP, C=C_AMP,
                E=m.E, nu=m.nu, c0=m.c0, RT=m.R * m.T, chi=m.chi, D=m.D)


def manufactured(element: str = "q4", n: int = 8, convention: str = "swelling",
                 plane: str = "strain") -> Manufactured:
    """The manufactured problem on an n × n mesh of ``element``, plane ``plane``."""
    if plane not in PLANES:
        raise ValueError(f"plane = {plane!r} is out of range: allowed one of {PLANES}")
    m = Material(convention=convention)
    mesh = rectangle(L, L, n, n, element)
    prm = _params(m)
    # the exact fields are those of both plane models; the loads are per model
    fn = lambda name: getattr(mms, name if name in ("ux", "uy", "c") else f"{name}_{plane}")
    field = lambda name: Field(lambda p, t: fn(name)(p[:, 0], p[:, 1], t, **prm))
    dirichlet = tuple(Dirichlet(f, side, field(f)) for side in ("left", "bottom")
                      for f in ("ux", "uy", "c"))
    dirichlet += (Dirichlet("c", "top", field("c")), Dirichlet("ux", "right", field("ux")),
                  Dirichlet("uy", "right", field("uy")))
    p = PlateProblem(mesh, get(element), m, dirichlet=dirichlet,
                     tractions=(traction("top", field("top_tx"), field("top_ty")),),
                     fluxes=(flux("right", field("right_flux")),),
                     initial_c=lambda xy: mms.c(xy[:, 0], xy[:, 1], 0.0, **prm), plane=plane,
                     body_force=Field(lambda p, t: np.column_stack(
                         [fn("fx")(p[:, 0], p[:, 1], t, **prm), fn("fy")(p[:, 0], p[:, 1], t, **prm)])),
                     source=field("source"))
    return Manufactured(p, prm, prm["T"])


def mms_errors(case: Manufactured, n_steps: int, scheme: str = "bdf2") -> tuple[float, float]:
    """Relative L2 errors of u and c at t_end after ``n_steps`` equal steps (smooth data: the
    monotonicity warning does not apply and is silenced)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MonotonicityWarning)
        *_, (t, s) = integrate(case.problem, np.linspace(0.0, case.t_end, n_steps + 1), scheme)
    p = case.problem
    rel = lambda v, name: (l2_error(p, v, case.exact(name, t))
                           / l2_error(p, 0 * v, case.exact(name, t)))
    return rel(s.u, "u"), rel(s.c, "c")


def spatial_study(element: str, convention: str = "swelling", plane: str = "strain",
                  sizes=None, n_steps: int | None = None) -> dict:
    """Errors and fitted rates over mesh refinement.  BDF2 with 200 steps (linear elements)
    or 800 (quadratic: their finest error, ~1.5e-5, would otherwise meet the time error,
    ~5e-6 at 200 steps) keeps the time error below a tenth of the spatial one."""
    quadratic = element in ("q9", "t6")
    sizes = sizes or ((4, 8, 16) if quadratic else (8, 16, 32))
    n_steps = n_steps or (800 if quadratic else 200)
    eu, ec = [], []
    for n in sizes:
        e = mms_errors(manufactured(element, n, convention, plane), n_steps)
        eu.append(e[0]), ec.append(e[1])
    h = [L / n for n in sizes]
    return {"h": h, "err_u": eu, "err_c": ec, "rate_u": fit_rate(h, eu), "rate_c": fit_rate(h, ec)}


def time_study(scheme: str, convention: str = "swelling", n_steps=(4, 8, 16, 32),
               element: str = "q9", n: int = 16, plane: str = "strain") -> dict:
    """Errors and fitted rate over time-step refinement on a fine Q9 mesh."""
    case = manufactured(element, n, convention, plane)
    dt, eu, ec = [], [], []
    for k in n_steps:
        e = mms_errors(case, k, scheme)
        dt.append(case.t_end / k), eu.append(e[0]), ec.append(e[1])
    return {"dt": dt, "err_u": eu, "err_c": ec, "rate_u": fit_rate(dt, eu),
            "rate_c": fit_rate(dt, ec)}
