"""Axisymmetric (r–z) elements and a manufactured solution of the body of revolution, with
sympy.

**Element integrals.**  With x = r, y = z and u_θ = 0, the strains are (Zienkiewicz & Taylor,
*The Finite Element Method*, vol. 1, §6.3)

    ε_rr = ∂u_r/∂r,  ε_zz = ∂u_z/∂z,  2ε_rz = ∂u_r/∂z + ∂u_z/∂r,  ε_θθ = u_r / r,

and every integral is over the ring, dV = 2πr dr dz.  The blocks of Eqs. (33)-(34) become
∫ Bᵀ C B dV with the hoop row N_a/r, ∫ ∇N·∇Nᵀ dV, ∫ N Nᵀ dV and ∫ B_vᵀ Nᵀ dV with
B_v = m·B, m = (1, 1, 0, 1).  All are polynomials in ξ, η on an affine cell except the
hoop–hoop part of K_s, ∫ N_a N_b / r · 2π dA, whose exact value has logarithms:
:func:`cell_integrals` integrates it by sympy, so the tests can measure how the Gauss rule of
the numeric kernels converges to it.

**Manufactured solution** on [0, L]² (r, z), smooth in 3D (u_r odd in r, u_z and c even):

    u_r = U sin(πr/L) sin(πz/(2L)) e^{−t/T}
    u_z = U cos(πr/(2L)) cos(πz/L) e^{−t/T}
    c   = C (1 + cos(πr/L) cos(πz/(2L))) e^{−t/T}

with the loads of the cylindrical equations, from the 3D law σ = λ tr ε I + 2μ ε + χRTc I:

    f_r = −(∂σ_rr/∂r + ∂σ_rz/∂z + (σ_rr − σ_θθ)/r),  f_z = −(∂σ_rz/∂r + ∂σ_zz/∂z + σ_rz/r),
    s   = ∂_t(c + c0 ε_v) − D (∂²c/∂r² + (1/r) ∂c/∂r + ∂²c/∂z²).

On the axis r = 0 only u_r = 0 is imposed: the weak form's weight r vanishes there, so u_z and
c take the natural condition (zero radial flux and shear, as symmetry requires).
"""
from __future__ import annotations

import sympy as sp

from .manufactured import LAM, MU, PARAMS, RT, D, L, T, U, C, c0, chi, t, x, y
from .plane import SHAPES, dot, eta, polys, product, reference_integral, shape_functions, strain_rows, xi


def elasticity_matrix() -> sp.Matrix:
    """Voigt C on (ε_rr, ε_zz, 2ε_rz, ε_θθ) in E, ν (the 3D law)."""
    lam, mu = LAM, MU
    return sp.Matrix([[lam + 2 * mu, lam, 0, lam], [lam, lam + 2 * mu, 0, lam],
                      [0, 0, mu, 0], [lam, lam, 0, lam + 2 * mu]])


def _cell_map(name: str, r0, a, b):
    """r(ξ, η), the Jacobian and the derivative scales of the affine cell with its corner
    (or its right angle) at (r0, 0) and sides a (along r), b (along z)."""
    if SHAPES[name] == "quad":
        return r0 + a * (xi + 1) / 2, a * b / 4, 2 / a, 2 / b
    return r0 + a * xi, a * b, 1 / a, 1 / b


def _over_r(expr, r, shape: str, cache: dict):
    """∫ expr / r over the reference cell, expr a polynomial (``Poly``) in ξ, η and r affine in ξ:
    term by term, each monomial's integral (with logarithms) computed once."""
    total = sp.Integer(0)
    for (i, j), coeff in expr.terms():
        if (i, j) not in cache:
            inner = (eta, -1, 1) if shape == "quad" else (eta, 0, 1 - xi)
            outer = (xi, -1, 1) if shape == "quad" else (xi, 0, 1)
            cache[i, j] = sp.integrate(sp.integrate(xi**i * eta**j, inner) / r, outer)
        total += coeff * cache[i, j]
    return total


def cell_integrals(name: str, r0, a, b, c_voigt: sp.Matrix | None = None) -> dict:
    """Exact ring integrals of one affine cell (see :func:`_cell_map`), r0 > 0: keys as
    :func:`hydrolab.derive.plane.cell_integrals` (``stiffness``, ``mass``, ``coupling``,
    ``elastic``), each with the weight 2πr; u dofs interleaved (u_r, u_z) per node."""
    c_voigt = elasticity_matrix() if c_voigt is None else c_voigt
    n = polys(shape_functions(name))
    r_expr, jac, sx, sy = _cell_map(name, r0, a, b)
    r = sp.Poly(r_expr, xi, eta)
    dx, dy = [f.diff(xi) * sx for f in n], [f.diff(eta) * sy for f in n]
    m = 2 * len(n)
    b_u = strain_rows(dx, dy, 4)                           # ε_θθ's row zero here, and
    hoop = [[sp.Poly(0, xi, eta)] * m for _ in range(3)]   # in hoop alone: N_a (times 1/r)
    hoop.append([n[k // 2] if k % 2 == 0 else sp.Poly(0, xi, eta) for k in range(m)])
    b_v = [(b_u[0][k] + b_u[1][k]) * r + hoop[3][k] for k in range(m)]   # r·B_v: a polynomial
    c_b, c_h = product(c_voigt, b_u), product(c_voigt, hoop)
    ring = lambda rows, cols, f: sp.Matrix(rows, cols, lambda p, q: 2 * sp.pi * jac * reference_integral(
        f(p, q), SHAPES[name]))
    cache: dict = {}
    over_r = sp.Matrix(m, m, lambda p, q: 2 * sp.pi * jac * _over_r(dot(hoop, c_h, p, q), r_expr,
                                                                    SHAPES[name], cache))
    elastic = ring(m, m, lambda p, q: dot(b_u, c_b, p, q) * r + dot(b_u, c_h, p, q)
                   + dot(hoop, c_b, p, q)) + over_r
    return {"stiffness": ring(len(n), len(n), lambda p, q: (dx[p] * dx[q] + dy[p] * dy[q]) * r),
            "mass": ring(len(n), len(n), lambda p, q: n[p] * n[q] * r),
            "coupling": ring(m, len(n), lambda p, q: b_v[p] * n[q]), "elastic": elastic}


def fields() -> dict[str, sp.Expr]:
    """Exact u_r (``ux``), u_z (``uy``) and c, x = r and y = z."""
    decay, pi = sp.exp(-t / T), sp.pi
    return {"ux": U * sp.sin(pi * x / L) * sp.sin(pi * y / (2 * L)) * decay,
            "uy": U * sp.cos(pi * x / (2 * L)) * sp.cos(pi * y / L) * decay,
            "c": C * (1 + sp.cos(pi * x / L) * sp.cos(pi * y / (2 * L))) * decay}


def loads(f: dict) -> dict[str, sp.Expr]:
    """Body force, ion source, top traction (n = +z) and right flux (n = +r), axisymmetric."""
    ur, uz, c = f["ux"], f["uy"], f["c"]
    err, ezz, ett = sp.diff(ur, x), sp.diff(uz, y), ur / x
    erz = (sp.diff(ur, y) + sp.diff(uz, x)) / 2
    ev = err + ezz + ett
    iso = LAM * ev + chi * RT * c
    s_rr, s_zz, s_tt, s_rz = iso + 2 * MU * err, iso + 2 * MU * ezz, iso + 2 * MU * ett, 2 * MU * erz
    laplace = sp.diff(c, x, 2) + sp.diff(c, x) / x + sp.diff(c, y, 2)
    return {"fx": -(sp.diff(s_rr, x) + sp.diff(s_rz, y) + (s_rr - s_tt) / x),
            "fy": -(sp.diff(s_rz, x) + sp.diff(s_zz, y) + s_rz / x),
            "source": sp.diff(c + c0 * ev, t) - D * laplace,
            "top_tx": s_rz, "top_ty": s_zz, "right_flux": -D * sp.diff(c, x)}


def data() -> dict[str, sp.Expr]:
    """The exact fields and their loads, named as in :func:`loads` with the fields."""
    f = fields()
    return {**f, **loads(f)}


__all__ = ["PARAMS", "cell_integrals", "data", "elasticity_matrix", "fields", "loads"]
