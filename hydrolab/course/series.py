"""The exact series of the 1D layer as a slider view: how many terms it needs, and how the
storage S sets its clock.

The layer 0 ≤ x ≤ L, closed at x = 0, with c = c_b at x = L from t = 0+, has
c/c_b = 1 − f, f = Σ_k 4(−1)^k/((2k+1)π) cos(a_k x) exp(−a_k² D t/S), a_k = (2k+1)π/(2L)
(Crank, *The Mathematics of Diffusion*, 2nd ed., Eq. (4.17); derived in notebook 02, §8).
With τ = D t/(S L²) the omitted terms k ≥ K are bounded, since |cos| ≤ 1 and the ratio of
consecutive terms is at most r = exp(−2π²τ(K+1)), by the geometric tail
a_K/(1 − r), a_K = 4/((2K+1)π) exp(−(2K+1)²π²τ/4).
The reference the view compares with is the method of images (Carslaw & Jaeger §3.3) for
τ < 0.05 and the 60-term series above it (its omitted terms are below 1e-790).
"""
from __future__ import annotations

import numpy as np

from ..verify import analytic
from ..errors import InputError

#: the times (s) at which the view draws the profiles
TIMES = (500.0, 2000.0, 8000.0, 30000.0)


def tail_bound(tau, terms: int) -> np.ndarray:
    """Bound on |f − f_K| for the series cut after ``terms`` terms, at τ = D t/(S L²) (array)."""
    tau = np.asarray(tau, dtype=float)
    n = 2 * terms + 1
    first = 4 / (n * np.pi) * np.exp(-n**2 * np.pi**2 * tau / 4)
    return first / (1 - np.exp(-2 * np.pi**2 * tau * (terms + 1)))


def profiles(terms: int, storage: float, d: float, length: float, n_x: int = 101) -> dict:
    """c/c_b on n_x points of the layer at :data:`TIMES`, with ``terms`` terms and converged.

    ``storage`` S (dimensionless, > 0), ``d`` the diffusivity D (m²/s), ``length`` L (m).
    Returns x (n_x,) m, t (nt,) s, tau (nt,), c_terms and c_exact (n_x, nt), error (nt,) the
    largest |difference| per time, bound (nt,) from :func:`tail_bound`.
    """
    if not (isinstance(terms, (int, np.integer)) and terms >= 1):
        raise InputError(f"terms = {terms!r} is out of range: allowed an integer >= 1")
    if not (np.isfinite(storage) and storage > 0):
        raise InputError(f"storage = {storage!r} is out of range: allowed a number > 0")
    x, t = np.linspace(0.0, length, n_x), np.array(TIMES)
    d_eff = d / storage
    tau = d_eff * t / length**2
    f_terms = analytic.cosine_series(x, t, length, d_eff, terms=int(terms))[0]
    short = tau < analytic.SHORT_TIME
    f_exact = analytic.cosine_series(x, t, length, d_eff)[0]
    if short.any():
        f_exact[:, short] = analytic.image_series(x, t[short], length, d_eff)[0]
    return {"x": x, "t": t, "tau": tau, "c_terms": 1 - f_terms, "c_exact": 1 - f_exact,
            "error": np.abs(f_terms - f_exact).max(axis=0), "bound": tail_bound(tau, terms)}


def draw(ax, terms: int, storage: float, d: float, length: float) -> dict:
    """Draw the profiles (lines: ``terms`` terms; dots: converged) into ``ax``; returns the
    :func:`profiles` dictionary."""
    p = profiles(terms, storage, d, length)
    ax.clear()
    for k, t in enumerate(p["t"]):
        line, = ax.plot(p["x"] * 1e3, p["c_terms"][:, k],
                        label=f"t = {t:g} s (τ = {p['tau'][k]:.3f}): error {p['error'][k]:.1e}"
                              f" ≤ {p['bound'][k]:.1e}")
        ax.plot(p["x"][::10] * 1e3, p["c_exact"][::10, k], "o", ms=3, color=line.get_color())
    ax.set(xlabel="x (mm)", ylabel="c / c_b", ylim=(-0.3, 1.3),
           title=f"{terms} term(s), S = {storage:.3f}: lines the cut series, dots converged")
    ax.legend(fontsize=8, loc="upper left")
    return p
