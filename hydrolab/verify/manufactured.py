"""Manufactured problems in 1D and 2D, built from the sympy-generated exact fields and loads
(``hydrolab/derive/manufactured_line.py`` and ``manufactured.py``; rung 2's 2D loads from
``manufactured_finite.py``).  Their data come from the material's own constants (E, ν, c0, RT,
χ, D) alone, not from the code under test."""
from __future__ import annotations

import warnings

import numpy as np

from . import generated_mms as mms2
from . import generated_mms_axi as mms_axi
from . import generated_mms_finite as mms_finite
from . import generated_mms_line as mms1
from ..fem.elements import get
from ..mesh import line, rectangle
from ..model import Material
from ..problem import Dirichlet, Field, Flux, Membrane, Problem, Traction, traction
from ..solve import MonotonicityWarning, integrate
from .cases import Case
from ..errors import InputError

L = 1e-3                     # m, the side of the domain
U_AMP, C_AMP = 1e-5, 10.0    # m, mol/m³
#: rung 2's amplitudes (m, mol/m³): displacement gradients up to πU/L ≈ 8 % and c up to
#: 2C ≈ 0.31 c0, so that the finite-strain terms are some 10 % of the loads
FINITE_AMPLITUDES = (2.5e-5, 25.0)
#: the geometries of rung 2's manufactured data and their suffixes in generated_mms_finite.py
FINITE_PLANES = {"strain": "strain", "axisymmetric": "axi"}


def _constants(m: Material) -> dict:
    return dict(E=m.E, nu=m.nu, c0=m.c0, RT=m.R * m.T, chi=m.chi, D=m.D)


def _source(module, name: str, model: str, prm: dict):
    """The ion source of ``model``: rung 1 adds ∂_t(c ε_v) (``log_<name>``); rung 2 has its
    own (``finite_<name>``)."""
    if model == "finite-strain":
        return lambda x, t: getattr(module, "finite_" + name)(*x, t, **prm)
    if model == "linear":
        return lambda x, t: getattr(module, name)(*x, t, **prm)
    return lambda x, t: getattr(module, name)(*x, t, **prm) + getattr(module, "log_" + name)(*x, t, **prm)


def line_case(element: str = "line3", n_el: int = 4, convention: str = "swelling",
              smooth: bool = True, material: Material | None = None, model: str = "linear",
              amplitudes: tuple[float, float] = (1e-6, C_AMP), quadratic: bool | None = None) -> Case:
    """The 1D manufactured problem on ``n_el`` elements, every term of both equations active.
    Its fields lie in the element's space at every time, so the error is the time scheme's
    alone; ``smooth=False`` makes them linear in t (every scheme then reproduces them to
    round-off).  T = 0.05 L²/D; the case runs from 0 to T.  ``model`` is the problem's (its
    source follows); ``amplitudes`` (U in m, C in mol/m³) scale u and c; ``quadratic`` fields
    on linear elements (default: quadratic fields only for quadratic elements) make the
    error the mesh's as well (a spatial study)."""
    m = material or Material(convention=convention)
    el = get(element, dim=1)
    prm = dict(L=L, T=0.05 * L**2 / m.D, U=amplitudes[0], C=amplitudes[1], K=1.0 if smooth else 0.0,
               Q=1.0 if (el.order == 2 if quadratic is None else quadratic) else 0.0, **_constants(m))
    field = lambda name: Field(lambda p, t: getattr(mms1, name)(p[:, 0], t, **prm))
    load = lambda name: field(("finite_" if model == "finite-strain" else "") + name)  # rung 2's own
    source = _source(mms1, "source", model, prm)
    p = Problem(line(L, n_el, el.order), el, m,
                dirichlet=(Dirichlet("u", "left", 0.0), Dirichlet("c", "right", field("c"))),
                tractions=(Traction("right", load("traction")),),
                fluxes=(Flux("left", load("left_flux")),),
                initial_c=lambda x: mms1.c(x, 0.0, **prm),
                body_force=load("body_force"), source=Field(lambda p, t: source((p[:, 0],), t)),
                model=model)
    exact = lambda name, t: (lambda x: getattr(mms1, name)(x, t, **prm))
    return Case(p, 0.0, prm["T"], exact, prm)


def plane_case(element: str = "q4", n: int = 8, convention: str = "swelling",
               plane: str = "strain", model: str = "linear", biot: float | None = None,
               amplitudes: tuple[float, float] | None = None) -> Case:
    """The 2D manufactured problem on an n × n mesh of ``element`` (square of side L), from
    its exact state at t = 0 to T = 0.05 L²/D; ``model`` is the problem's (its source
    follows).  ``biot``: the right side's flux is a membrane instead, of permeance
    h = Bi·D/L, its bath c_bath = c − J·n/h from the exact c and flux (so that
    h (c − c_bath) is the exact J·n).

    ``model = "finite-strain"`` (rung 2) takes rung 2's own data for every load (body force,
    nominal traction, nominal flux, source: ``generated_mms_finite.py``), ``plane`` "strain"
    or "axisymmetric" (the body of revolution of :func:`~.manufactured_axi.axisymmetric_case`:
    u_r = 0 on the axis, the other fields natural there), and by default the larger
    :data:`FINITE_AMPLITUDES`.  ``amplitudes`` (U in m, C in mol/m³) scale u and c (default
    U_AMP, C_AMP for the other models)."""
    if model == "finite-strain":
        return _finite_plane_case(element, n, convention, plane, biot, amplitudes or FINITE_AMPLITUDES)
    if plane not in ("strain", "stress"):
        raise InputError(f"plane = {plane!r} is out of range: allowed 'strain' or 'stress'")
    u_amp, c_amp = amplitudes or (U_AMP, C_AMP)
    m = Material(convention=convention)
    prm = dict(L=L, T=0.05 * L**2 / m.D, U=u_amp, C=c_amp, **_constants(m))
    # the exact fields are those of both plane models; the loads are per model
    fn = lambda name: getattr(mms2, name if name in ("ux", "uy", "c") else f"{name}_{plane}")
    at = lambda name: (lambda p, t: fn(name)(p[:, 0], p[:, 1], t, **prm))
    dirichlet = tuple(Dirichlet(f, side, Field(at(f))) for side in ("left", "bottom")
                      for f in ("ux", "uy", "c"))
    conditions = square_conditions(at, dirichlet, mms2.c, prm)
    if biot is not None:
        h = biot * m.D / L
        bath = lambda q, t: at("c")(q, t) - at("right_flux")(q, t) / h
        conditions.update(fluxes=(), membranes=(Membrane("right", h, Field(bath)),))
    p = Problem(rectangle(L, L, n, n, element), get(element, dim=2), m, plane=plane, model=model,
                source=Field(lambda p, t: _source(mms2, f"source_{plane}", model, prm)((p[:, 0], p[:, 1]), t)),
                **conditions)
    return Case(p, 0.0, prm["T"], exact_fields(at), prm)


def _finite_plane_case(element: str, n: int, convention: str, plane: str, biot: float | None,
                       amplitudes: tuple[float, float]) -> Case:
    """:func:`plane_case` for rung 2: the exact fields of the plane (``generated_mms``) or of the
    body of revolution (``generated_mms_axi``), every load rung 2's (``generated_mms_finite``)."""
    if plane not in FINITE_PLANES:
        raise InputError(f"plane = {plane!r} is out of range for model = 'finite-strain': allowed "
                         f"one of {tuple(FINITE_PLANES)}")
    m = Material(convention=convention)
    prm = dict(L=L, T=0.05 * L**2 / m.D, U=amplitudes[0], C=amplitudes[1], **_constants(m))
    suffix = FINITE_PLANES[plane]
    exact = mms2 if plane == "strain" else mms_axi
    fn = lambda name: (getattr(exact, name) if name in ("ux", "uy", "c")
                       else getattr(mms_finite, f"finite_{name}_{suffix}"))
    at = lambda name: (lambda p, t: fn(name)(p[:, 0], p[:, 1], t, **prm))
    if plane == "strain":
        dirichlet = tuple(Dirichlet(f, side, Field(at(f))) for side in ("left", "bottom")
                          for f in ("ux", "uy", "c"))
    else:                          # as axisymmetric_case: u_r = 0 on the axis, the rest natural
        dirichlet = (Dirichlet("ux", "left", 0.0),)
        dirichlet += tuple(Dirichlet(f, "bottom", Field(at(f))) for f in ("ux", "uy", "c"))
    conditions = square_conditions(at, dirichlet, exact.c, prm)
    if biot is not None:
        h = biot * m.D / L
        bath = lambda q, t: at("c")(q, t) - at("right_flux")(q, t) / h
        conditions.update(fluxes=(), membranes=(Membrane("right", h, Field(bath)),))
    source = _source(mms_finite, f"source_{suffix}", "finite-strain", prm)
    p = Problem(rectangle(L, L, n, n, element), get(element, dim=2), m, plane=plane, model="finite-strain",
                source=Field(lambda p, t: source((p[:, 0], p[:, 1]), t)), **conditions)
    return Case(p, 0.0, prm["T"], exact_fields(at), prm)


def square_conditions(at, dirichlet: tuple, c_exact, prm: dict) -> dict:
    """The conditions both square manufactured problems share, as Problem keywords:
    ``dirichlet`` and c on the top, u on the right, the total traction on the top, the flux on
    the right, the body force and the exact initial c; ``at(name)`` gives a field's
    ``fn(points, t)``."""
    field = lambda name: Field(at(name))
    dirichlet += (Dirichlet("c", "top", field("c")), Dirichlet("ux", "right", field("ux")),
                  Dirichlet("uy", "right", field("uy")))
    return dict(dirichlet=dirichlet, tractions=(traction("top", field("top_tx"), field("top_ty")),),
                fluxes=(Flux("right", field("right_flux")),),
                body_force=Field(lambda p, t: np.column_stack([at("fx")(p, t), at("fy")(p, t)])),
                initial_c=lambda xy: c_exact(xy[:, 0], xy[:, 1], 0.0, **prm))


def exact_fields(at):
    """``exact(name, t)`` -> a function of points: u as (n, 2), c as (n,)."""
    def exact(name, t):
        if name == "u":
            return lambda q: np.column_stack([at("ux")(q, t), at("uy")(q, t)])
        return lambda q: at(name)(q, t)
    return exact


def nodal_errors(case: Case, times, scheme: str, at: str = "all", **options) -> tuple[float, float]:
    """Nodal error of u and of c, each relative to the field's largest value, for
    ``integrate(case.problem, times, scheme, **options)``: the largest over ``times``
    (``at="all"``) or at the last time (``at="end"``, the global error whose order the
    schemes promise)."""
    p = case.problem
    x = p.mesh.nodes[:, 0] if p.mesh.dim == 1 else p.mesh.nodes
    eu = ec = 0.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MonotonicityWarning)
        for t, s in integrate(p, times, scheme, **options):
            u, c = case.exact("u", t)(x), case.exact("c", t)(x)
            now = (np.abs(s.u - u).max() / np.abs(u).max(), np.abs(s.c - c).max() / np.abs(c).max())
            eu, ec = (max(eu, now[0]), max(ec, now[1])) if at == "all" else now
    return eu, ec
