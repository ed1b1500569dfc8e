"""A manufactured solution of the full coupled, time-dependent 2D system, with sympy.

Exact fields on [0, L]² (L in m, T in s, U in m, C in mol/m³):

    u_x = U sin(πx/L) sin(πy/(2L)) e^{−t/T}
    u_y = U sin(πx/(2L)) cos(πy/L) e^{−t/T}
    c   = C (1 + sin(πx/L) cos(πy/(2L))) e^{−t/T}

The data that make them solve the 2D problem are derived here from first principles, with
only the material's own constants as parameters: E, ν, c0, RT, the sign χ = ±1 of the
chemical term and D.  Nothing of the package's plane models (λ*, β, the capacity factor) is
used: the 3D law is written out and reduced to the plane by sympy, so the rates measured
with these data test that reduction as well.

* 3D isotropic law, Eq. (14) with H_ij = χ RT δ_ij:
  σ = λ tr(ε) I + 2μ ε + χ RT c I, λ = Eν/((1+ν)(1−2ν)), μ = E/(2(1+ν)).
* Plane strain: ε_zz = 0.  Plane stress: σ_zz = 0, solved for ε_zz (static condensation of
  the out-of-plane strain; Hughes, *The Finite Element Method*, §2.7).
* Equilibrium, Eq. (17) without inertia: f = −∇·σ over the in-plane components.
* Conservation of ions, Eq. (20) with a source: s = ∂_t(c + c0 ε_v) − D ∇²c, where
  ε_v = ε_xx + ε_yy + ε_zz is the 3D volume strain.  Rung 1 of the model ladder (content
  (c0 + c)(1 + ε_v) − c0, :mod:`hydrolab.derive.ladder`) adds ``log_source`` = ∂_t(c ε_v).

The top edge (n = +y) carries the total traction σ·n, the right edge the outward flux
−D ∂c/∂x; the other edges are Dirichlet.  :func:`data` returns the fields once and the
loads per plane model, named ``<load>_strain`` and ``<load>_stress``.
"""
from __future__ import annotations

import sympy as sp
from ..errors import InputError

x, y, t = sp.symbols("x y t", real=True)
L, T, U, C = sp.symbols("L T U C", positive=True)
E, c0, RT, D = sp.symbols("E c0 RT D", positive=True)
nu = sp.Symbol("nu", real=True)            # -1 < ν < 1/2
chi = sp.Symbol("chi", real=True)          # ±1: σ = C:ε + χ RT c I
PARAMS = (L, T, U, C, E, nu, c0, RT, chi, D)
PLANES = ("strain", "stress")

#: Lamé's constants from E and ν (isotropic elasticity).
LAM = E * nu / ((1 + nu) * (1 - 2 * nu))
MU = E / (2 * (1 + nu))


def fields() -> dict[str, sp.Expr]:
    """Exact u_x, u_y, c."""
    decay = sp.exp(-t / T)
    pi = sp.pi
    return {"ux": U * sp.sin(pi * x / L) * sp.sin(pi * y / (2 * L)) * decay,
            "uy": U * sp.sin(pi * x / (2 * L)) * sp.cos(pi * y / L) * decay,
            "c": C * (1 + sp.sin(pi * x / L) * sp.cos(pi * y / (2 * L))) * decay}


def stress_3d(eps: sp.Matrix, c: sp.Expr) -> sp.Matrix:
    """σ = λ tr(ε) I + 2μ ε + χ RT c I (3 × 3), Eq. (14) with H_ij = χ RT δ_ij."""
    eye = sp.eye(3)
    return LAM * eps.trace() * eye + 2 * MU * eps + chi * RT * c * eye


def strain_3d(f: dict, plane: str) -> sp.Matrix:
    """The 3D strain of the in-plane fields, ε_zz from the plane model's condition."""
    if plane not in PLANES:
        raise InputError(f"plane = {plane!r} is out of range: allowed one of {PLANES}")
    exx, eyy = sp.diff(f["ux"], x), sp.diff(f["uy"], y)
    exy = (sp.diff(f["ux"], y) + sp.diff(f["uy"], x)) / 2
    ezz = sp.Symbol("epsilon_zz")
    eps = sp.Matrix([[exx, exy, 0], [exy, eyy, 0], [0, 0, ezz]])
    if plane == "strain":                                # ε_zz = 0
        value = sp.Integer(0)
    else:                                                # σ_zz = 0 (Hughes, §2.7)
        value, = sp.solve(sp.Eq(stress_3d(eps, f["c"])[2, 2], 0), ezz)
    return eps.subs(ezz, value)


def loads(f: dict, plane: str) -> dict[str, sp.Expr]:
    """Body force, ion source, top traction and right-edge flux of one plane model."""
    eps = strain_3d(f, plane)
    sig = stress_3d(eps, f["c"])
    eps_v = eps.trace()                                  # 3D volume strain of Eq. (20)
    laplace_c = sp.diff(f["c"], x, 2) + sp.diff(f["c"], y, 2)
    return {"fx": -(sp.diff(sig[0, 0], x) + sp.diff(sig[0, 1], y)),
            "fy": -(sp.diff(sig[1, 0], x) + sp.diff(sig[1, 1], y)),
            "source": sp.diff(f["c"] + c0 * eps_v, t) - D * laplace_c,
            "log_source": sp.diff(f["c"] * eps_v, t),
            "top_tx": sig[0, 1], "top_ty": sig[1, 1],
            "right_flux": -D * sp.diff(f["c"], x)}


def data() -> dict[str, sp.Expr]:
    """The exact fields (``ux``, ``uy``, ``c``) and, per plane model, ``fx``, ``fy``,
    ``source``, ``log_source``, ``top_tx``, ``top_ty``, ``right_flux`` with the suffix ``_strain`` or
    ``_stress``."""
    f = fields()
    out = dict(f)
    for plane in PLANES:
        out.update({f"{name}_{plane}": expr for name, expr in loads(f, plane).items()})
    return out
