"""Exact series solutions of the 1D layer (uniaxial strain), used for verification.

The layer occupies 0 ≤ x ≤ L with u = 0 and no ion flux at x = 0, and a prescribed total
traction σ(L) and concentration c(L) at x = L.  Equilibrium (19) makes σ uniform, so
ε = (σ − χ RT c)/(λ+2μ), and conservation (20) becomes S ∂c/∂t + c0 σ̇/(λ+2μ) = D ∂²c/∂x²
with S = 1 − χ RT c0/(λ+2μ).  The series below are the classical cosine series of this
diffusion problem (Carslaw & Jaeger, *Conduction of Heat in Solids*, §3.3; Terzaghi's
consolidation for the traction load); their derivation is in ``notebooks/02_governing``.
"""
from __future__ import annotations

import numpy as np

from .material import Material


def _modes(x, t, length, d_eff, tol=1e-17, max_terms=20000):
    """Terms k = 0..N-1 of (4/π)(-1)^k/(2k+1) cos(a_k x) exp(-a_k² D t), a_k = (2k+1)π/(2L).

    Returns (coefficient·decay (N, nt) , a (N,)) so callers can form cos or sin sums.
    """
    t = np.atleast_1d(np.asarray(t, dtype=float))
    tmin = max(float(t.min()), 0.0)
    if tmin > 0.0:
        n = int(np.sqrt(-np.log(tol) * 4 * length**2 / (np.pi**2 * d_eff * tmin)) / 2) + 2
        n = min(max(n, 4), max_terms)
    else:
        n = max_terms
    k = np.arange(n)
    a = (2 * k + 1) * np.pi / (2 * length)
    coef = 4.0 / np.pi * (-1.0) ** k / (2 * k + 1)
    decay = np.exp(-np.outer(a**2, d_eff * t))
    return coef[:, None] * decay, a


def _profile(x, t, length, d_eff):
    """f(x,t) = Σ ... cos(a x) and its integral F = ∫0^x f, shapes (nx, nt); f(x,0) = 1 on [0, L)."""
    x = np.atleast_1d(np.asarray(x, dtype=float))
    w, a = _modes(x, t, length, d_eff)
    f = np.cos(np.outer(x, a)) @ w
    big_f = (np.sin(np.outer(x, a)) / a) @ w
    at_start = np.atleast_1d(np.asarray(t, dtype=float)) <= 0.0   # the series' limit, exactly
    f[:, at_start] = (x < length).astype(float)[:, None]
    big_f[:, at_start] = np.minimum(x, length)[:, None]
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
    return -material.c0 * traction / (modulus * material.storage(modulus))
