"""Example 4 reduced to its strip, as a slider view: how the loaded width sets the balance and
the clock, and how a probe's peak falls and comes later the further it is from the load.

Away from the plate's faces the field is nearly uniform in y, so the example is close to the
1D problem S ċ = D c'' on 0 ≤ x ≤ L with closed ends, c = Δc on the strips 0 ≤ x ≤ w and
L − w ≤ x ≤ L at t = 0 and 0 elsewhere, S between the confined and free storages
(:func:`hydrolab.course.example4.storage_limits`).  Separation of variables with the cosine
modes of closed ends gives (Crank, *The Mathematics of Diffusion*, 2nd ed., §4.3.2, a Fourier
cosine series of the initial data)

    c(x, t) = Δc 2w/L + Σ_{m even ≥ 2} (4Δc/(mπ)) sin(mπw/L) cos(mπx/L) exp(−(mπ/L)² D t/S):

the odd modes vanish because the two strips are mirror images, and the constant term is the
balance, which only the loaded area fixes.  With a = (π/L)² D t/S the terms beyond m = K are
bounded by (4Δc/(Kπ)) e^(−a K²)/(1 − e^(−4aK)), which sets K for the earliest time drawn.
"""
from __future__ import annotations

import numpy as np

from ..model import Material
from .example4 import TABLE1, peak_time, storage_limits
from ..errors import InputError

LENGTH = 22e-3                      #: m, the plate's length
INCREMENT = 441.0                   #: mol/m³, the strips' initial increment
TIMES = np.geomspace(1.0, 2e6, 241)  #: s, the times drawn
TAIL = 1e-9                         #: bound on the cut series, relative to Δc


def _check(width: float, probe: float) -> None:
    if not (np.isfinite(width) and 0 < width <= LENGTH / 2):
        raise InputError(f"width = {width!r} m is out of range: allowed 0 < width <= {LENGTH / 2}")
    if not (np.isfinite(probe) and 0 <= probe <= LENGTH):
        raise InputError(f"probe = {probe!r} m is out of range: allowed 0 <= probe <= {LENGTH}")


def modes_needed(diffusivity: float, t_min: float) -> int:
    """The even K beyond which the series' terms at t ≥ t_min are below :data:`TAIL` Δc."""
    a = (np.pi / LENGTH) ** 2 * diffusivity * t_min
    k = 2
    while 4 / (k * np.pi) * np.exp(-a * k * k) / (1 - np.exp(-4 * a * k)) > TAIL:
        k += 2
    return k


def strip_series(x, times, width: float, diffusivity: float) -> np.ndarray:
    """c (mol/m³, above c0) of the strip problem at ``x`` (n_x,) m and ``times`` (nt,) s > 0,
    (nt, n_x); ``diffusivity`` is D/S in m²/s."""
    x, times = np.atleast_1d(np.asarray(x, float)), np.atleast_1d(np.asarray(times, float))
    m = np.arange(2, modes_needed(diffusivity, times.min()) + 1, 2)
    k = m * np.pi / LENGTH
    amp = 4 * INCREMENT / (m * np.pi) * np.sin(k * width)                  # (nm,)
    decay = np.exp(-np.outer(times, k**2) * diffusivity)                  # (nt, nm)
    return INCREMENT * 2 * width / LENGTH + (decay * amp) @ np.cos(np.outer(k, x))


def image_series(x, times, width: float, diffusivity: float, images: int = 40) -> np.ndarray:
    """The same solution by images (Carslaw & Jaeger, *Conduction of Heat in Solids*, §2.2):
    closed ends reflect the strips into a row of strips of width 2w centred at jL, so
    c = (Δc/2) Σ_j [erf((x − jL + w)/(2√(Dt/S))) − erf((x − jL − w)/(2√(Dt/S)))],
    |j| ≤ ``images``; (nt, n_x).  An independent form, for checking :func:`strip_series`."""
    from scipy.special import erf
    x, times = np.atleast_1d(np.asarray(x, float)), np.atleast_1d(np.asarray(times, float))
    root = 2 * np.sqrt(diffusivity * times)[:, None, None]
    centre = x[None, :, None] - LENGTH * np.arange(-images, images + 1)[None, None, :]
    return INCREMENT / 2 * (erf((centre + width) / root) - erf((centre - width) / root)).sum(-1)


def histories(width: float, probe: float, material: Material = TABLE1) -> dict:
    """c (mol/m³, total) at the probe and at x = 0 over :data:`TIMES`, for the two limiting
    storages: {"t", "probe": (nt, 2), "s1": (nt, 2), "storages": (S_conf, S_free),
    "balance": c0 + Δc 2w/L, "peak": [(value, time) per storage] at the probe, the time
    from :func:`~hydrolab.course.example4.peak_time`, NaN for a probe inside a strip}."""
    _check(width, probe)
    storages = storage_limits(material)
    probe_c, s1_c = [], []
    for s in storages:
        c = strip_series([probe, 0.0], TIMES, width, material.D / s) + material.c0
        probe_c.append(c[:, 0])
        s1_c.append(c[:, 1])
    probe_c, s1_c = np.column_stack(probe_c), np.column_stack(s1_c)
    inside = probe <= width or probe >= LENGTH - width          # c falls from Δc: no peak
    return {"t": TIMES, "probe": probe_c, "s1": s1_c, "storages": storages,
            "balance": material.c0 + INCREMENT * 2 * width / LENGTH,
            "peak": [(float(v.max()), np.nan if inside else peak_time(TIMES, v))
                     for v in probe_c.T]}


def draw(ax, width: float, probe: float, material: Material = TABLE1) -> dict:
    """Draw the probe's history (band between the two storages), S1 and the balance into
    ``ax`` (concentrations in kmol/m³, t on a log axis); returns :func:`histories`."""
    h = histories(width, probe, material)
    ax.clear()
    t, kmol = h["t"], 1e-3
    ax.fill_between(t, h["probe"][:, 0] * kmol, h["probe"][:, 1] * kmol, color="C1", alpha=0.35,
                    label=f"probe at x = {probe * 1e3:.2f} mm (band: S_conf to S_free)")
    ax.plot(t, h["s1"] * kmol, color="C0", lw=1.0)
    ax.plot([], [], color="C0", label="x = 0 (S1), both storages")
    ax.axhline(h["balance"] * kmol, color="0.3", ls=":", label=f"balance {h['balance'] * kmol:.4f}")
    value, when = h["peak"][0]
    peak = (f"probe peak {value * kmol:.4f} kmol/m³ at {when:.3g} s (confined storage)"
            if np.isfinite(when) else "the probe is in the strip: no peak")
    ax.set(xscale="log", xlabel="t (s)", ylabel="c (kmol/m³)", ylim=(0.15, 0.62),
           title=f"w = {width * 1e3:.3f} mm: {peak}")
    ax.title.set_fontsize(9)
    ax.legend(fontsize=8, loc="upper right")
    return h
