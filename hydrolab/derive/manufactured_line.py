"""A manufactured solution of the coupled 1D system (uniaxial strain), with sympy.

Exact fields on [0, L] (L in m, T in s, U in m, C in mol/m³), quadratic in x so that the
quadratic element holds them exactly at every time, and with time factors g_u, g_c that
are linear in t when K = 0 (every scheme then reproduces them to round-off) and smooth
otherwise (the error is then the time discretisation's alone):

    u = U (x/L + Q (x/L)²) g_u(t),       g_u = 1 + t/T + K sin(t/T)
    c = C (1 + x/L − Q (x/L)²) g_c(t),   g_c = 1 − t/(2T) + K (1 − cos(t/T))

(Q = 1 for the quadratic element; Q = 0 gives fields the linear element holds exactly.)
The material enters only through its own constants E, ν, c0, RT and χ (σ = (λ+2μ) ε + χ RT c,
λ = Eν/((1+ν)(1−2ν)), μ = E/(2(1+ν)), written here, not taken from the code).  The body force
f = −∂σ/∂x (Eq. (19)) and the ion source s = ∂t(c + c0 ε) − D ∂²c/∂x² (Eq. (20)) make the
fields a solution; every term of both equations is non-zero.  u = 0 at x = 0; the right end
carries the total traction σ(L, t); the left end the outward flux q̄ = J·n = D ∂c/∂x(0, t)
(n = −1); c is prescribed at x = L.  ``log_source`` = ∂t(c ε) is what rung 1 of the model ladder
(:mod:`hydrolab.derive.ladder`, content (c0 + c)(1 + ε) − c0) adds to the source.
"""
from __future__ import annotations

import sympy as sp

x, t = sp.symbols("x t", real=True)
L, T, U, C, K, Q = sp.symbols("L T U C K Q", real=True)
E, nu, c0, RT, D = sp.symbols("E nu c0 RT D", positive=True)
chi = sp.Symbol("chi", real=True)
PARAMS = (L, T, U, C, K, Q, E, nu, c0, RT, chi, D)


def fields() -> dict[str, sp.Expr]:
    """Exact u (m) and c (mol/m³)."""
    s = x / L
    g_u = 1 + t / T + K * sp.sin(t / T)
    g_c = 1 - t / (2 * T) + K * (1 - sp.cos(t / T))
    return {"u": U * (s + Q * s**2) * g_u, "c": C * (1 + s - Q * s**2) * g_c}


def stress(f: dict) -> sp.Expr:
    """Total stress σ = (λ+2μ) ∂u/∂x + χ RT c in uniaxial strain."""
    lam = E * nu / ((1 + nu) * (1 - 2 * nu))
    mu = E / (2 * (1 + nu))
    return (lam + 2 * mu) * sp.diff(f["u"], x) + chi * RT * f["c"]


def finite_strain(f: dict) -> dict[str, sp.Expr]:
    """The data of rung 2 (finite strain, :mod:`hydrolab.derive.ladder`) for the same fields:
    nominal stress P = P_el(1 + ∂u/∂X) + χ RT c with the neo-Hookean P_el, content
    (c0 + c)(1 + ∂u/∂X) and nominal flux −D/(1 + ∂u/∂X) ∂c/∂X, written out here from the strong
    form (the ladder's P_el is taken as derived there, with these Lamé constants)."""
    from . import ladder
    lam = E * nu / ((1 + nu) * (1 - 2 * nu))
    mu = E / (2 * (1 + nu))
    strain = sp.diff(f["u"], x)
    p_el = ladder.nominal_stress().subs({ladder.lam_s: lam, ladder.mu_s: mu}).subs(ladder.eps, strain)
    nominal = p_el + chi * RT * f["c"]
    flux = -D / (1 + strain) * sp.diff(f["c"], x)
    return {"finite_body_force": -sp.diff(nominal, x),
            "finite_source": sp.diff((c0 + f["c"]) * (1 + strain), t) + sp.diff(flux, x),
            "finite_traction": nominal.subs(x, L),
            "finite_left_flux": (-flux).subs(x, 0)}


def data() -> dict[str, sp.Expr]:
    """Exact fields, body force, source, right-end traction and left-end outward flux (and
    rung 2's, :func:`finite_strain`)."""
    f = fields()
    sigma = stress(f)
    return {**f, **finite_strain(f),
            "body_force": -sp.diff(sigma, x),
            "source": sp.diff(f["c"] + c0 * sp.diff(f["u"], x), t) - D * sp.diff(f["c"], x, 2),
            "log_source": sp.diff(f["c"] * sp.diff(f["u"], x), t),
            "traction": sigma.subs(x, L),
            "left_flux": (D * sp.diff(f["c"], x)).subs(x, 0)}
