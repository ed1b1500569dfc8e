"""Example 4 of the paper: what the scene's calibration fixed, and what it predicts.

Two numbers of the scene were fitted to the paper: the loaded width (from the balance
0.17 kmol/m³; a closed free plate conserves ∫c) and the position of S2 (where the peak is
nearest 0.275 kmol/m³).  Agreement with those two is calibration, not reproduction.  What
the fit did not fix are the time scales, which depend on D, E and ν through the storage S of
the reduced diffusion equation S ċ = D ∇²c.  They are predicted here from Table 1 (never
from a scene's own material, so a scene whose material drifts from the paper's fails them).
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from ..io import Result, Scene
from ..model import Material
from ..solve.stepping.bdf2 import coefficients
from ..errors import InputError

#: Table 1 of the paper, written out: the material the predictions assume.
TABLE1 = Material(E=1.08e6, nu=0.1, D=4.9e-10, c0=159.0, T=298.0, R=8.314, convention="swelling")

#: Relative margins beyond each predicted bracket (the reasons are in the docstring of
#: :func:`example4_predictions`).
EX4_TOLERANCE = {"s1_half_time": 0.01, "s2_peak_time": 0.01, "decay_time": 0.005}


def storage_limits(material: Material) -> tuple[float, float]:
    """Storage S = 1 − χ RT c0/M of the two limiting mechanical states of a plane-strain
    plate, as (laterally confined, free in its plane): M = λ + 2μ (uniaxial strain, the state
    of a thin layer at a free face, and of any field in an unbounded body) and M = λ + μ (both
    in-plane stresses zero, the state of a field varying slowly along a free plate).

    For the swelling convention the elastic response ε_v[c] of any free body satisfies, as
    quadratic forms, RT⟨c,c⟩/(λ+2μ) ≤ ⟨c, ε_v[c]⟩ ≤ RT⟨c,c⟩/(λ+μ): the upper bound from
    ε:C:ε ≥ (λ+μ) ε_v² (in 2D ε:ε ≥ ε_v²/2), the lower from the minimum of the potential
    energy with the unbounded body's (irrotational) response as trial field.  The storage
    operator of ċ therefore lies between these two numbers.
    """
    return material.storage(material.oedometric), material.storage(material.plane_strain_bulk)


def strip_fraction(q: float) -> float:
    """φ(kH) = 8 sinh²(kH/2) / (kH (kH + sinh kH)): where the storage of the field cos(kx),
    uniform across an infinite plane-strain strip of height H with free faces, lies between
    the confined (φ = 0) and the free (φ = 1) limits: S = S_conf + φ (S_free − S_conf).

    Derivation (checked with sympy): the uniaxial field u_x = RT sin(kx)/((λ+2μ)k) balances
    the chemical term but leaves σ_yy = −2μ RT cos(kx)/(λ+2μ) on the faces; the symmetric
    homogeneous Navier solution u_x = sin kx (A cosh ky + B ky sinh ky), u_y = cos kx
    (C sinh ky − B ky cosh ky), C = B (λ+3μ)/(λ+μ) − A (the Fourier-series solution of the
    strip, Timoshenko & Goodier, *Theory of Elasticity*, Ch. 3), removes it; the mean of
    ε_v cos kx over the strip then gives φ.  φ → 1 as kH → 0 and φ ≈ 4/(kH) as kH → ∞; it
    does not depend on ν.

    >>> round(strip_fraction(1e-4), 6), round(strip_fraction(2 * np.pi * 4 / 22), 4)
    (1.0, 0.9978)
    """
    return float(8 * np.sinh(q / 2) ** 2 / (q * (q + np.sinh(q))))


def bdf2_gains(rates: np.ndarray, times: np.ndarray) -> np.ndarray:
    """Amplitude of each mode ẏ = −s y, y(0) = 1, at ``times`` under the scheme the scenes use:
    one backward-Euler step, then variable-step BDF2 (as in :mod:`hydrolab.solve.stepping.bdf2`)."""
    g = np.ones((times.size, rates.size))
    dt = np.diff(times)
    if times.size > 1:
        g[1] = 1 / (1 + rates * dt[0])
    for k in range(2, times.size):
        a0, a1, a2 = coefficients(dt[k - 1] / dt[k - 2])
        g[k] = (a1 * g[k - 1] - a2 * g[k - 2]) / (a0 + rates * dt[k - 1])
    return g


def line_eigenvalue(theta, h: float):
    """κ_h = 6 (1 − cos θ) / (h² (2 + cos θ)), θ = kh: the eigenvalue of the mode cos(kx) on a
    uniform row of linear elements with consistent mass and closed ends (the nodal values of
    cos(mπx/L) are exact eigenvectors: insert them in the rows of K = tridiag(−1, 2, −1)/h and
    M = tridiag(1, 4, 1) h/6, the end rows being halves); κ_h = k² (1 + (kh)²/12 + …)."""
    return 6 * (1 - np.cos(theta)) / (h**2 * (2 + np.cos(theta)))


def strip_reference(scene: Scene, diffusivity: float, points, times=None,
                    exact: bool = False) -> np.ndarray:
    """c (mol/m³) at ``points`` (x, m) over ``times`` (default ``scene.times()``), (nt, n_p),
    from the 1D problem S ċ = D c'' with closed ends, diffusivity = D/S, on the scene's own
    node row and initial nodal values (the strip as the mesh represents it: nodes on the
    region border carry area-weighted means), linear elements with consistent mass, advanced
    by the scene's scheme (``exact``: exactly in time, each mode by its exponential).

    On a structured Q4 mesh a field uniform in y stays uniform and obeys exactly this 1D
    system (mass and stiffness are tensor products and the y-stiffness kills constants), so
    the reference differs from the plate only through the plate's mechanics, which the
    storage S stands for.  Its continuous limit is the strip solution by images,
    c = (c_i/2)[erf((w−x)/(2√(Dt))) + erf((w+x)/(2√(Dt)))] (Carslaw & Jaeger, *Conduction of
    Heat in Solids*, §2.2; Crank, *The Mathematics of Diffusion*, Eq. (2.15)).
    """
    if not exact and scene.integrator_options()["scheme"] != "bdf2":
        raise InputError("strip_reference: scheme out of range: allowed 'bdf2' (or exact=True)")
    times = scene.times() if times is None else np.asarray(times, dtype=float)
    p = scene.problem
    xy, c_init = p.mesh.nodes, p.initial_concentration()
    row = np.flatnonzero(np.isclose(xy[:, 1], xy[:, 1].min()))
    row = row[np.argsort(xy[row, 0])]
    x, c_row = xy[row, 0], c_init[row]
    n, h = x.size, np.diff(x).mean()
    if np.ptp(np.diff(x)) > 1e-9 * h:
        raise InputError("strip_reference: graded mesh out of range: allowed uniform in x")
    theta = np.pi * np.arange(n) / (n - 1)                # mode m: cos(mπx/L), θ = mπh/L
    kappa = line_eigenvalue(theta, h)
    modes = np.cos(np.outer(np.arange(n), theta))          # (node, mode)
    mv = 4 * modes
    mv[1:] += modes[:-1]
    mv[:-1] += modes[1:]
    mv[[0, -1]] -= 2 * modes[[0, -1]]
    mv *= h / 6                                            # M @ modes
    amplitude = (mv.T @ c_row) / np.einsum("im,im->m", modes, mv)
    rates = diffusivity * kappa
    gains = np.exp(-np.outer(times, rates)) if exact else bdf2_gains(rates, times)
    nodal = (gains * amplitude) @ modes.T
    px = np.atleast_1d(np.asarray(points, dtype=float))
    j = np.clip(np.searchsorted(x, px) - 1, 0, n - 2)
    w = (px - x[j]) / h
    return nodal[:, j] * (1 - w) + nodal[:, j + 1] * w


def peak_time(times: np.ndarray, values: np.ndarray) -> float:
    """Time of the maximum: vertex of the parabola in ln t through the largest sample and its
    two neighbours (the kept times are geometric, so ln t is their natural scale)."""
    k = int(np.argmax(values))
    if not 1 <= k < values.size - 1:
        return float("nan")
    lt = np.log(times[k - 1:k + 2])
    a, b, _ = np.polyfit(lt, values[k - 1:k + 2], 2)
    return float(np.exp(-b / (2 * a)))


def half_time(times: np.ndarray, values: np.ndarray) -> float:
    """First time the values fall to half their initial value (linear in ln t between
    samples)."""
    below = np.flatnonzero(values <= values[0] / 2)
    if below.size == 0 or below[0] < 2:
        return float("nan")
    j = below[0]
    return float(np.exp(np.interp(values[0] / 2, values[[j, j - 1]], np.log(times[[j, j - 1]]))))


def decay_time(times: np.ndarray, values: np.ndarray, window) -> float:
    """Decay time 1/s of a single mode seen through the scheme: the s for which one mode
    ẏ = −s y, advanced by variable-step BDF2 from the two samples at the window's start,
    lands on the sample at its end (so the scheme's own damping of the mode is not mistaken
    for physics).  NaN when the values are not positive or no s fits."""
    inside = np.flatnonzero((times >= window[0]) & (times <= window[1]))
    if inside.size < 3:
        return float("nan")
    j, e = inside[0], inside[-1]
    t, v = times[j - 1:e + 1], values[j - 1:e + 1]
    if np.any(v[[0, 1, -1]] <= 0):
        return float("nan")

    def landing(s):
        y = [v[0], v[1]]
        for k in range(2, t.size):
            a0, a1, a2 = coefficients((t[k] - t[k - 1]) / (t[k - 1] - t[k - 2]))
            y.append((a1 * y[-1] - a2 * y[-2]) / (a0 + s * (t[k] - t[k - 1])))
        return y[-1] - v[-1]

    scale = 1 / (window[1] - window[0])
    grid = scale * np.geomspace(1e-3, 1e3, 121)
    f = np.array([landing(s) for s in grid])
    change = np.flatnonzero(np.sign(f[:-1]) != np.sign(f[1:]))
    if change.size == 0:
        return float("nan")
    i = change[0]
    return float(1 / brentq(landing, grid[i], grid[i + 1], xtol=1e-14 * grid[i], rtol=1e-12))


def example4_predictions(scene: Scene, material: Material = TABLE1) -> dict:
    """Predicted brackets (low, high) in s, from Table 1 and the scene's geometry, mesh,
    initial strip and time grid (the calibrated inputs), never from its material:

    * ``s1_half_time``, ``s2_peak_time``: the half-decay time of S1 and the peak time of S2
      in :func:`strip_reference` with diffusivity D/S_free and D/S_conf (:func:`storage_limits`).
      For a mode's rate the two limits are a theorem (next item); for these transient times
      they are the two limiting states, not a theorem: early on the ions sit in a thin layer
      at the free end, laterally held by the cold plate (near confined), and spread later
      (towards free).  With Table 1, and with 10 D, D/10, 3 E each against its own limits,
      the plate's times lay 6–8 % (S1) and 15–19 % (S2) of the way from the confined to the
      free limit; with ν = 0.3, S2 lay 3 % in and S1 0.3 % below its confined limit.  The
      margin (1 %) covers that and what the replicated scheme and estimators do not cancel:
      against grids four times finer they move the plate's times by 0.5–0.9 % and the
      reference's by 0.2–0.8 %, so the uncancelled part is under 0.4 %.
    * ``decay_time``: the slowest symmetric mode, the late approach to the balance.  The
      generalised eigenvalue problem D K φ = s B φ (B the storage operator) with
      S_low ≤ B ≤ S_high gives, by the Courant–Fischer min–max principle, s between
      D κ/S_high and D κ/S_low, κ the smallest nonzero Neumann eigenvalue of the rectangle
      among fields symmetric about x = L/2, on the mesh (:func:`line_eigenvalue` of
      cos(2πx/L); the height's modes, (π/H)², are higher).  The free limit bounds the decay
      time from above.  From below: the trial field cos(2πx/L) (B-orthogonal to constants,
      whose response is uniform) has a storage at least that of the strip's displacement
      (:func:`strip_fraction`; admissible in the free plate with the symmetry line fixed,
      and exact over one period), so s ≤ D κ/S_strip.  The bracket is 0.04 % wide.  The margin
      (0.5 %) covers the finite-element elastic response being stiffer than the exact strip
      trial (cells of 0.5 mm in y against 1/k = 3.5 mm: an energy error of about
      (k h_y)²/12 ≈ 2e-3 of S − 1, 0.08 % of the decay time) and the next mode's share at
      the window's start (:func:`decay_window`).
    """
    s_conf, s_free = storage_limits(material)
    xy = scene.problem.mesh.nodes
    lx, ly = np.ptp(xy[:, 0]), np.ptp(xy[:, 1])
    probes = scene.probes()
    xs = [probes["S1"][0], probes["S2"][0]]
    times = scene.times()
    out = {"s1_half_time": [], "s2_peak_time": []}
    for s in sorted((s_conf, s_free)):
        c = strip_reference(scene, material.D / s, xs)
        out["s1_half_time"].append(half_time(times, c[:, 0]))
        out["s2_peak_time"].append(peak_time(times, c[:, 1]))
    hx = np.diff(np.unique(np.round(xy[:, 0], 12)))
    if np.ptp(hx) > 1e-9 * hx.mean():
        raise InputError("example4_predictions: graded mesh out of range: allowed uniform in x")
    k = 2 * np.pi / lx                                     # the slowest symmetric mode
    kappa = line_eigenvalue(k * hx.mean(), hx.mean())
    s_strip = s_conf + strip_fraction(k * ly) * (s_free - s_conf)
    taus = sorted(s / (material.D * kappa) for s in (s_strip, s_free))
    out["decay_time"] = taus
    return {name: tuple(v) for name, v in out.items()}


def decay_window(predictions: dict) -> tuple[float, float]:
    """Where the slowest symmetric mode is measured: from 1.5 to 5 predicted decay times
    (the next symmetric mode seen in S1 − S3, cos(6πx/L), decays 9 times faster: its share of
    the rate at the start is under 8 e^(−12); at the end S1 − S3 is still ~e^(−5) of its
    start, far above round-off)."""
    tau = predictions["decay_time"][1]
    return 1.5 * tau, 5.0 * tau


def example4_measured(result: Result, predictions: dict) -> dict:
    """The same quantities measured on a run of Example 4 (every step kept)."""
    t = result.times
    s1, s2, s3 = (result.probe(n) for n in ("S1", "S2", "S3"))
    return {"s1_half_time": half_time(t, s1), "s2_peak_time": peak_time(t, s2),
            "decay_time": decay_time(t, s1 - s3, decay_window(predictions))}


def within(value: float, bracket, margin: float) -> bool:
    """value inside [low (1 − margin), high (1 + margin)] (False for NaN)."""
    return bool(bracket[0] * (1 - margin) <= value <= bracket[1] * (1 + margin))
