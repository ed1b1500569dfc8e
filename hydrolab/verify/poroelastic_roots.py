"""The well-posedness checks, the roots of the characteristic equations and the series
machinery of the poroelastic benchmarks (:mod:`hydrolab.verify.poroelastic`), and the search
for the Mandel–Cryer peak.

In each benchmark the pressure obeys, for t > 0, ṗ + β₀⟨ṗ⟩ = c∇²p with p = 0 on the drained
face, ⟨·⟩ the mean over the body and β₀ a constant of the case (derived in
:mod:`hydrolab.verify.poroelastic`; the argument that follows is ours).  Its modes are the
eigenvectors of −c∇² (Dirichlet) against the mass I + β₀⟨·⟩, a rank-one change of the
identity.  While c > 0 and 1 + β₀ > 0 (what the check_* functions demand) the eigenvalues are
real, positive and interlace with those of the plain Dirichlet problem (whose modes all have a
nonzero mean): each root β lies alone between two consecutive Dirichlet roots, the interval
below for β₀ > 0 (M > 0), the one above for −1 < β₀ < 0 (M < 0).  If 1 + β₀ < 0 one mode
grows: the problem is ill posed.  The roots are found by bisection on these brackets, where
the characteristic function changes sign exactly once: none is missed, none found twice.
"""
from __future__ import annotations

import math
from functools import lru_cache
from typing import Callable, NamedTuple

import numpy as np
from scipy.optimize import minimize_scalar
from scipy.special import j0, j1, jn_zeros

from ..model.material import STORAGE_TOLERANCE
from ..errors import InputError

#: smallest positive dimensionless time c t/a² the series serve (t = 0 gives the undrained
#: limit exactly); at τ_min the first omitted term carries exp(−β_N² τ_min) ≤ exp(−40) ≈ 4e-18
TAU_MIN = 1e-6
EXPONENT = 40.0


def check_constants(biot) -> None:
    """Raise InputError unless λ, G, M, κ are finite, G > 0, K = λ + 2G/3 > 0 and κM > 0."""
    given = (f"lam = {biot.lam!r} Pa, G = {biot.G!r} Pa, M = {biot.M!r} Pa, "
             f"kappa = {biot.kappa!r} m^2/(Pa s)")
    if not all(math.isfinite(v) for v in (biot.lam, biot.G, biot.M, biot.kappa)):
        raise InputError(f"{given}: allowed finite numbers")
    if not (biot.G > 0 and biot.K > 0):
        raise InputError(f"{given}: allowed G > 0 and K = lam + 2G/3 > 0")
    if not biot.kappa * biot.M > 0:
        raise InputError(f"{given}: allowed kappa*M > 0 (M and kappa of one sign)")


def _refuse(biot, case: str, name: str, value: float, scale: float, allowed: str):
    if not value > STORAGE_TOLERANCE * scale:
        raise InputError(f"ill-posed {case}: needs {name} > 0, but lam = {biot.lam:.6g} Pa, "
                         f"G = {biot.G:.6g} Pa, M = {biot.M:.6g} Pa give {name} = {value:.6g} "
                         f"Pa; allowed {allowed}")


def check_terzaghi(biot) -> None:
    """Raise InputError unless λ+2G+M > 0 (c > 0: the undrained constrained modulus)."""
    m = biot.oedometric
    _refuse(biot, "Terzaghi column", "lam+2G+M", m + biot.M, m, f"M > {-m:.6g} Pa")


def check_mandel(biot) -> None:
    """Raise InputError unless λ+G+M > 0 (the undrained plane-strain modulus λ_u + G)."""
    s = biot.lam + biot.G
    _refuse(biot, "Mandel problem", "lam+G+M", s + biot.M, s, f"M > {-s:.6g} Pa")


def check_cryer(biot, case: str = "Cryer sphere") -> None:
    """Raise InputError unless K_u = K + M > 0 (also the cylinder's condition)."""
    _refuse(biot, case, "K_u = K+M", biot.K_u, biot.K, f"M > {-biot.K:.6g} Pa")


def check_cylinder(biot) -> None:
    """Raise InputError unless K_u = K + M > 0."""
    check_cryer(biot, "unconfined cylinder")


def series(shapes, weights, beta, tau, at_zero) -> np.ndarray:
    """Σ_k shapes[:, k] weights[k] exp(−β_k² τ) (n, m); columns at τ = 0 get at_zero (n,)."""
    out = (shapes * weights) @ np.exp(-np.outer(beta**2, tau))
    out[:, tau == 0] = np.asarray(at_zero, dtype=float).reshape(-1, 1)
    return out


def as_array(x) -> np.ndarray:
    """x as a float array of at least one dimension."""
    return np.atleast_1d(np.asarray(x, dtype=float))


def time_factor(t, c: float, length: float) -> np.ndarray:
    """τ = c t / length² for times t (m,) ≥ 0 (s); raises InputError for t < 0 or for
    0 < τ < :data:`TAU_MIN`, where the series would need more than ~2000 terms."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    tau = c * t / length**2
    bad = (t < 0) | np.isnan(t) | ((tau > 0) & (tau < TAU_MIN * (1 - 1e-9)))
    if bad.any():
        raise InputError(f"t = {float(t[bad][0])!r} s is out of range: allowed t = 0 "
                         f"(undrained) or c t/a^2 >= {TAU_MIN:g}, i.e. t >= "
                         f"{TAU_MIN * length**2 / c:.6g} s")
    return tau


def n_terms(tau: np.ndarray, spacing: float = np.pi) -> int:
    """Number N of terms with β_N² τ_min ≥ :data:`EXPONENT` for roots about ``spacing`` apart
    (rounded up to a multiple of 64, so that the cached roots are reused)."""
    live = tau[(tau > 0) & np.isfinite(tau)]
    tau_min = live.min() if live.size else 1.0
    n = int(np.ceil(np.sqrt(EXPONENT / tau_min) / spacing)) + 2
    return 64 * (n // 64 + 1)


def bisect(g: Callable, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Roots of g, one in each bracket [lo_i, hi_i] where g changes sign (vectorised
    bisection to the last bit: 64 halvings of brackets at most π wide)."""
    lo, hi = lo.astype(float).copy(), hi.astype(float).copy()
    g_lo = np.sign(g(lo))
    if np.any(g_lo * np.sign(g(hi)) >= 0):
        raise ArithmeticError("a bracket without a sign change: the case is not well posed")
    for _ in range(64):
        mid = 0.5 * (lo + hi)
        same = np.sign(g(mid)) == g_lo
        lo, hi = np.where(same, mid, lo), np.where(same, hi, mid)
    return 0.5 * (lo + hi)


def _frozen(x: np.ndarray) -> np.ndarray:
    x.setflags(write=False)
    return x


class Series:
    """Base of the cases of :mod:`hydrolab.verify.poroelastic`: a case has ``biot``, the
    drainage length ``a`` (m), the undrained pressure ``p0`` (Pa), its check ``_check(biot)``,
    its limits ``_limit(drained)`` and its modes: ``_roots(n)`` (n,), the weights
    ``_weights(β)`` (n,) and the shapes ``_shapes(x, β)`` (len(x), n) of p."""

    def __post_init__(self) -> None:
        self._check(self.biot)

    def undrained(self) -> dict:
        """The state at t = 0+: a dict of the case's quantities (see its ``_limit``)."""
        return self._limit(drained=False)

    def drained(self) -> dict:
        """The state as t → ∞: a dict of the case's quantities (see its ``_limit``)."""
        return self._limit(drained=True)

    def tau(self, t) -> np.ndarray:
        """Dimensionless times τ = c t/a² (m,) of the times t (m,) (s)."""
        return time_factor(t, self.biot.c, self.a)

    def _pressure_tau(self, x: np.ndarray, tau: np.ndarray) -> np.ndarray:
        beta = self._roots(n_terms(tau))
        at_zero = np.where(np.abs(x) < self.a, self.p0, 0.0)
        return series(self._shapes(x, beta), self._weights(beta), beta, tau, at_zero)

    def pressure(self, x, t) -> np.ndarray:
        """Pore pressure p (Pa) at positions x (n,) (m) and times t (m,) (s): (n, m)."""
        return self._pressure_tau(as_array(x), self.tau(t))

    def _sum(self, t, coefficients, at_zero: float) -> np.ndarray:
        """Σ_k coefficients(β)_k exp(−β_k² τ) (m,) at the times t (m,); at_zero at t = 0."""
        tau = self.tau(t)
        beta = self._roots(n_terms(tau))
        return series(coefficients(beta)[None, :], 1.0, beta, tau, at_zero)[0]

    def _mean_pressure(self, t, mean_shape) -> np.ndarray:
        """The mean of p over the body (m,), from the mean of each mode shape."""
        return self._sum(t, lambda b: mean_shape(b) * self._weights(b), self.p0)


@lru_cache(maxsize=64)
def mandel_roots(A: float, n: int) -> np.ndarray:
    """First n positive roots (n,) of tan β = A β, i.e. of sin β/β − A cos β = 0.

    Mandel's equation (Abousleiman et al. 1996: A = (1 − ν)/(ν_u − ν)); here
    A = (λ+2G)(λ+G+M)/(G M) (> 1 for M > 0, < 0 for the well-posed M < 0).  Brackets: the
    Dirichlet–Neumann roots (k − ½)π; β_k ∈ ((k−1)π, (k−½)π) if A > 1, ((k−½)π, kπ) if A < 0.
    """
    k = np.arange(1, n + 1)
    lo, hi = ((k - 1) * np.pi, (k - 0.5) * np.pi) if A > 1 else ((k - 0.5) * np.pi, k * np.pi)
    return _frozen(bisect(lambda b: np.sinc(b / np.pi) - A * np.cos(b), lo, hi))


def _sphere_j1_over_x(b):
    """(sin β − β cos β)/β³ = j₁(β)/β, by its Taylor series below β = 0.01."""
    small = np.abs(b) < 0.01
    safe = np.where(small, 1.0, b)
    exact = (np.sin(safe) - safe * np.cos(safe)) / safe**3
    return np.where(small, 1 / 3 - b**2 / 30 + b**4 / 840, exact)


@lru_cache(maxsize=64)
def cryer_roots(eta: float, n: int) -> np.ndarray:
    """First n positive roots (n,) of (1 − η β²) tan β = β, i.e. of
    (sin β − β cos β)/β³ − η sin β/β = 0, the form of Cryer's (1963) equation, with
    η = K_u(λ+2G)/(4 G M) derived in :class:`hydrolab.verify.poroelastic.Cryer` (> 1/3 for
    M > 0, < 0 for the well-posed M < 0).  Brackets: the Dirichlet roots kπ;
    β_k ∈ ((k−1)π, kπ) if η > 0, (kπ, (k+1)π) if η < 0."""
    k = np.arange(1, n + 1)
    lo, hi = ((k - 1) * np.pi, k * np.pi) if eta > 0 else (k * np.pi, (k + 1) * np.pi)
    return _frozen(bisect(lambda b: _sphere_j1_over_x(b) - eta * np.sinc(b / np.pi), lo, hi))


@lru_cache(maxsize=64)
def cylinder_roots(C: float, n: int) -> np.ndarray:
    """First n positive roots (n,) of J₁(β) = C β J₀(β), i.e. of C J₀(β) − J₁(β)/β = 0, with
    C = 3 K_u (λ+2G)/(8 G M) (> 1/2 for M > 0, < 0 for the well-posed M < 0); derived in
    :class:`hydrolab.verify.poroelastic.Cylinder`.  Brackets: the zeros j₀,ₖ of J₀;
    β_k ∈ (j₀,ₖ₋₁, j₀,ₖ) (j₀,₀ = 0) or (j₀,ₖ, j₀,ₖ₊₁)."""
    zeros = np.concatenate([[0.0], jn_zeros(0, n + 1)])
    lo, hi = (zeros[:-2], zeros[1:-1]) if C > 0 else (zeros[1:-1], zeros[2:])

    def g(b):
        small = b < 1e-3
        return C * j0(b) - np.where(small, 0.5 - b**2 / 16, j1(b) / np.where(small, 1.0, b))
    return _frozen(bisect(g, lo, hi))


class Peak(NamedTuple):
    """The Mandel–Cryer overshoot: ``ratio`` = max p/p0 at the centre, at dimensionless time
    ``tau`` = c t/a², i.e. at ``time`` (s).  ratio = 1, tau = time = 0: no overshoot."""

    ratio: float
    tau: float
    time: float


def peak(ratio: Callable, time_scale: float) -> Peak:
    """Maximise ``ratio(tau)`` (tau (m,) → p(0, τ)/p0 (m,)) over τ ∈ [1e-5, 10]: a log grid of
    241 points, then a bounded Brent search on log τ between the best point's neighbours.
    ``time_scale`` = a²/c (s)."""
    grid = np.geomspace(1e-5, 10.0, 241)
    values = ratio(grid)
    i = int(np.argmax(values))
    if i == 0 and values[0] <= 1.0:
        return Peak(1.0, 0.0, 0.0)
    lo, hi = np.log10(grid[max(i - 1, 0)]), np.log10(grid[min(i + 1, grid.size - 1)])
    best = minimize_scalar(lambda s: -ratio(np.array([10.0**s]))[0], bounds=(lo, hi),
                           method="bounded", options={"xatol": 1e-9})
    tau = 10.0**best.x
    return Peak(float(-best.fun), float(tau), float(tau * time_scale))


def overshoot(case: Series) -> Peak:
    """The Mandel–Cryer overshoot of a case's centre pressure: Peak(ratio = max p(0, t)/p0,
    tau = c t/a², time (s)) at the maximum, by :func:`peak` (independent of the load); p0 is
    the undrained centre pressure.  (1, 0, 0) when p/p0 only falls from 1 (as it does for the
    "printed" hydrogel, M < 0)."""
    return peak(lambda tau: case._pressure_tau(np.zeros(1), tau)[0] / case.p0,
                case.a**2 / case.biot.c)
