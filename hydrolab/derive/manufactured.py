"""A manufactured solution of the full coupled, time-dependent 2D system, with sympy.

Exact fields on [0, L]² (L in m, T in s, U in m, C in mol/m³):

    u_x = U sin(πx/L) sin(πy/(2L)) e^{−t/T}
    u_y = U sin(πx/(2L)) cos(πy/L) e^{−t/T}
    c   = C (1 + sin(πx/L) cos(πy/(2L))) e^{−t/T}

The body force f = −∇·σ and the ion source s = ∂_t(S c + c0 β ∇·u) − D ∇²c make them
solve (19)-(20) with σ = C:ε + χRTβ c I (plane strain: λ* = λ, β = 1, S = 1; plane stress:
see :mod:`hydrolab.plate`).  The top edge carries the traction σ·n, the right edge the
outward flux −D ∂c/∂x; the other edges are Dirichlet.  Material symbols enter as arguments,
so one generated function serves both conventions and both plane models.
"""
from __future__ import annotations

import sympy as sp

x, y, t = sp.symbols("x y t", real=True)
L, T, U, C = sp.symbols("L T U C", positive=True)
lam, mu, D, c0_beta, capacity = sp.symbols("lam mu D c0_beta capacity", positive=True)
chi_rt_beta = sp.Symbol("chi_rt_beta", real=True)
PARAMS = (L, T, U, C, lam, mu, chi_rt_beta, c0_beta, capacity, D)


def fields() -> dict[str, sp.Expr]:
    """Exact u_x, u_y, c."""
    decay = sp.exp(-t / T)
    pi = sp.pi
    return {"ux": U * sp.sin(pi * x / L) * sp.sin(pi * y / (2 * L)) * decay,
            "uy": U * sp.sin(pi * x / (2 * L)) * sp.cos(pi * y / L) * decay,
            "c": C * (1 + sp.sin(pi * x / L) * sp.cos(pi * y / (2 * L))) * decay}


def stress(f: dict) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """Total (σ_xx, σ_yy, σ_xy)."""
    exx, eyy = sp.diff(f["ux"], x), sp.diff(f["uy"], y)
    gxy = sp.diff(f["ux"], y) + sp.diff(f["uy"], x)
    p = chi_rt_beta * f["c"]
    return (lam * (exx + eyy) + 2 * mu * exx + p, lam * (exx + eyy) + 2 * mu * eyy + p, mu * gxy)


def data() -> dict[str, sp.Expr]:
    """Exact fields with the body force, source, top traction and right-edge flux."""
    f = fields()
    sxx, syy, sxy = stress(f)
    div_u = sp.diff(f["ux"], x) + sp.diff(f["uy"], y)
    laplace_c = sp.diff(f["c"], x, 2) + sp.diff(f["c"], y, 2)
    return {**f,
            "fx": -(sp.diff(sxx, x) + sp.diff(sxy, y)),
            "fy": -(sp.diff(sxy, x) + sp.diff(syy, y)),
            "source": sp.diff(capacity * f["c"] + c0_beta * div_u, t) - D * laplace_c,
            "top_tx": sxy, "top_ty": syy,
            "right_flux": -D * sp.diff(f["c"], x)}
