"""Exact series solutions of the 1D layer (uniaxial strain), used for verification.

The layer occupies 0 ≤ x ≤ L with u = 0 and no ion flux at x = 0, and a prescribed total
traction σ(L) and concentration c(L) at x = L.  Equilibrium (19) makes σ uniform, so
ε = (σ − χ RT c)/(λ+2μ), and conservation (20) becomes S ∂c/∂t + c0 σ̇/(λ+2μ) = D ∂²c/∂x²
with S = 1 − χ RT c0/(λ+2μ).  The series below are the classical cosine series of this
diffusion problem (Carslaw & Jaeger, *Conduction of Heat in Solids*, §3.3, with its image
series at short times; Terzaghi's consolidation for the traction load); their derivation is in ``notebooks/02_governing``.
"""
from __future__ import annotations

import numpy as np
from scipy.special import erfc

from ..model import Material


SHORT_TIME = 0.05   # below τ = D t / L² the image (erfc) series is used, above the cosine series


def cosine_series(x, t, length, d_eff, terms=60):
    """f and F = ∫0^x f from the eigenfunction series (τ ≥ SHORT_TIME: the first omitted term
    is below exp(−(2·60+1)²π²/4 · 0.05) ≈ 1e-790)."""
    k = np.arange(terms)
    a = (2 * k + 1) * np.pi / (2 * length)
    w = (4.0 / np.pi * (-1.0) ** k / (2 * k + 1))[:, None] * np.exp(-np.outer(a**2, d_eff * t))
    return np.cos(np.outer(x, a)) @ w, (np.sin(np.outer(x, a)) / a) @ w


def _erfc_integral(z):
    """G(z) = z erfc(z) − exp(−z²)/√π, an antiderivative of erfc."""
    return z * erfc(z) - np.exp(-z**2) / np.sqrt(np.pi)


def image_series(x, t, length, d_eff):
    """f and F from the method of images (Carslaw & Jaeger §3.3), for 0 < τ < SHORT_TIME:
    1 − f = Σ_n (−1)^n [erfc(((2n+1)L − x)/s) + erfc(((2n+1)L + x)/s)], s = 2√(D t)."""
    s = 2 * np.sqrt(d_eff * t)[None, :]
    xx = x[:, None]
    one_minus_f, integral = np.zeros((x.size, t.size)), np.zeros((x.size, t.size))
    for n in range(int(6 * s.max() / length) + 3):           # erfc(3) ~ 2e-5 per 2L: ample
        a, sign = (2 * n + 1) * length, (-1.0) ** n
        one_minus_f += sign * (erfc((a - xx) / s) + erfc((a + xx) / s))
        integral += sign * s * (_erfc_integral((a + xx) / s) - _erfc_integral((a - xx) / s))
    return 1.0 - one_minus_f, xx - integral


def _profile(x, t, length, d_eff):
    """f(x,t): S f_t = D f_xx with f(x,0) = 1, f(L,t) = 0, f_x(0,t) = 0, and F = ∫0^x f;
    shapes (nx, nt).  At t = 0, f = 1 on [0, L) and 0 at x = L, exactly."""
    x = np.atleast_1d(np.asarray(x, dtype=float))
    t = np.atleast_1d(np.asarray(t, dtype=float))
    f, big_f = np.empty((x.size, t.size)), np.empty((x.size, t.size))
    tau = d_eff * t / length**2
    start, short, long_ = tau <= 0.0, (tau > 0.0) & (tau < SHORT_TIME), tau >= SHORT_TIME
    f[:, start] = (x < length).astype(float)[:, None]
    big_f[:, start] = np.minimum(x, length)[:, None]
    if short.any():
        f[:, short], big_f[:, short] = image_series(x, t[short], length, d_eff)
    if long_.any():
        f[:, long_], big_f[:, long_] = cosine_series(x, t[long_], length, d_eff)
    return f, big_f


def concentration_load(x, t, material: Material, length: float, c_b: float):
    """Layer at c = 0, σ = 0, with c(L) = c_b from t = 0 on; traction-free at x = L.

    Parameters
    ----------
    x : array (nx,) of positions in [0, L] (m).
    t : array (nt,) of times ≥ 0 (s).
    material : the :class:`Material` (its convention sets χ).
    length : L (m).  c_b : boundary concentration increment (mol/m³).

    Returns
    -------
    c, u : arrays (nx, nt): concentration increment (mol/m³) and displacement (m).

    >>> m = Material()
    >>> c, u = concentration_load([0.0, 1e-3], [1e9], m, 1e-3, 10.0)   # steady state
    >>> [round(float(v), 9) for v in c[:, 0]]
    [10.0, 10.0]
    >>> bool(u[1, 0] > 0)                # the swelling convention swells
    True
    """
    x = np.atleast_1d(np.asarray(x, dtype=float))
    f, big_f = _profile(x, t, length, material.effective_diffusivity())
    c = c_b * (1.0 - f)
    integral_c = c_b * (x[:, None] - big_f)
    u = -material.chi * material.RT * integral_c / material.oedometric
    return c, u


def traction_load(x, t, material: Material, length: float, traction: float):
    """Layer at rest, total traction σ(L) = ``traction`` (Pa, < 0 compresses) from t = 0+ on.

    c(L) = 0 (the bath keeps the reference concentration).  At t = 0+ the layer responds
    without ion exchange: c = c_i = −c0 σ/((λ+2μ) S) everywhere, then relaxes (Terzaghi).

    Returns
    -------
    c, u : arrays (nx, nt), as in :func:`concentration_load`.
    """
    x = np.atleast_1d(np.asarray(x, dtype=float))
    modulus = material.oedometric
    s = material.storage(modulus)
    f, big_f = _profile(x, t, length, material.effective_diffusivity())
    c_i = -material.c0 * traction / (modulus * s)
    c = c_i * f
    u = (traction * x[:, None] - material.chi * material.RT * c_i * big_f) / modulus
    return c, u


def undrained_concentration(material: Material, traction: float) -> float:
    """c_i = −c0 σ/((λ+2μ) S) (mol/m³): the instantaneous response to a sudden traction."""
    modulus = material.oedometric
    material.check_well_posed(modulus)
    return -material.c0 * traction / (modulus * material.storage(modulus))


def robin_roots(biot: float, terms: int) -> np.ndarray:
    """The first ``terms`` positive roots β_n of β tan β = Bi, β_n in (nπ, nπ + π/2)
    (Carslaw & Jaeger, *Conduction of Heat in Solids*, §3.11; Crank, *The Mathematics of
    Diffusion*, §4.3.4), found as the roots of β sin β − Bi cos β, which changes sign there."""
    from scipy.optimize import brentq
    g = lambda b: b * np.sin(b) - biot * np.cos(b)
    return np.array([brentq(g, n * np.pi + 1e-300 * (n == 0), n * np.pi + np.pi / 2)
                     for n in range(terms)])


def membrane_load(x, t, material: Material, length: float, c_b: float, h: float,
                  terms: int = 200):
    """Layer at c = 0, σ = 0, behind a skin of permeance ``h`` (m/s) at x = L: the outward
    flux −D ∂c/∂x = h (c − c_b) there from t = 0 on, the bath at c_b; traction-free at x = L.

    With Bi = h L / D: c/c_b = 1 − Σ A_n cos(β_n x/L) exp(−β_n² D_eff t/L²), β_n tan β_n = Bi,
    A_n = 2 sin β_n / (β_n + sin β_n cos β_n) (same references as :func:`robin_roots`), and
    u = −χRT ∫0^x c /(λ+2μ) as for :func:`concentration_load`.  Bi → ∞ gives that function's
    series (β_n → (n + ½)π).  ``terms`` = 200 is ample for τ = D_eff t/L² ≥ 0.01 (the first
    omitted term is below exp(−200²π²·0.01) ≈ 1e-1700).

    >>> m = Material()
    >>> c, _ = membrane_load([0.0, 1e-3], [1e9], m, 1e-3, 10.0, h=1e-9)   # steady state
    >>> [round(float(v), 9) for v in c[:, 0]]
    [10.0, 10.0]
    """
    x = np.atleast_1d(np.asarray(x, dtype=float))
    t = np.atleast_1d(np.asarray(t, dtype=float))
    beta = robin_roots(h * length / material.D, terms)
    a = 2 * np.sin(beta) / (beta + np.sin(beta) * np.cos(beta))
    decay = a[:, None] * np.exp(-np.outer(beta**2, material.effective_diffusivity() * t) / length**2)
    c = c_b * (1.0 - np.cos(np.outer(x, beta) / length) @ decay)
    integral_c = c_b * (x[:, None] - (np.sin(np.outer(x, beta) / length) * length / beta) @ decay)
    u = -material.chi * material.RT * integral_c / material.oedometric
    return c, u
