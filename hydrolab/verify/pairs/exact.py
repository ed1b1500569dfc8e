"""The exact stationary state of :mod:`hydrolab.verify.pairs.scenario`, derived here from the
3D law σ = λ tr(ε) I + 2μ ε + χ RT c I (Eqs. (14)-(15)) alone, not from the code's cases.

With the loads constant and the body drained, c is uniform (c_b for the concentration load
and behind the membrane, 0 otherwise) and so are the strains (principal: 1 along x or r, 2 along y or z, 3 out of the
plane or the hoop), found from three conditions:

* the loaded direction (1 in 1D, 2 in 2D): σ = S (traction, plate), σ = −p (pressure),
  ε = δ / A (a prescribed displacement), σ = 0 (a concentration load);
* the free side (2D): σ_1 = 0;
* the third direction: ε_2 = ε_3 = 0 in 1D (a confined layer), ε_3 = 0 in plane strain,
  σ_3 = 0 in plane stress, ε_3 = ε_1 on a body of revolution (u_r = ε r: the hoop strain
  u_r / r equals ∂u_r/∂r).

u = (ε_1 x, ε_2 y) is then exact for every element (a linear field), and so are the strain,
the stress, the flux (zero), the content and the energy below.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from .scenario import A, FINAL, MATERIAL


@dataclass(frozen=True)
class Stationary:
    """The uniform stationary state: c (mol/m³), principal strains (3,) and stresses (3,)
    (Pa), the volume V (m in 1D, m² per unit thickness in 2D, m³ for a body of revolution)."""

    c: float
    strain: np.ndarray
    stress: np.ndarray
    volume: float
    geometry: str


def neo_hookean(stretch: float) -> float:
    """P_el (Pa) of the compressible neo-Hookean solid W = μ/2 (I_1 − 3) − μ ln J + λ/2 (ln J)²
    in uniaxial strain (J = stretch): μ (λ_s − 1/λ_s) + λ ln(λ_s) / λ_s (Holzapfel,
    *Nonlinear Solid Mechanics*, §6.5), rung 2's law."""
    m = MATERIAL
    return m.mu * (stretch - 1 / stretch) + m.lam * np.log(stretch) / stretch


def _law(eps: np.ndarray, c: float) -> np.ndarray:
    m = MATERIAL
    return m.lam * eps.sum() + 2 * m.mu * eps + m.chi * m.RT * c


def stationary(config: dict) -> Stationary:
    """The exact state at the end of the configuration's run (not for a flux load)."""
    g, load = config["geometry"], config["load"]
    one = g == "1d"
    c = FINAL["c"] if load in ("c", "membrane") else 0.0
    s = {"traction": FINAL["traction"], "plate": FINAL["plate"],
         "pressure": -FINAL["pressure"], "c": 0.0, "membrane": 0.0}.get(load)
    m, rows, rhs = MATERIAL, [], []
    stress_row = lambda i: np.array([m.lam + 2 * m.mu * (j == i) for j in range(3)])
    strain_row = lambda i: np.eye(3)[i]
    chem = m.chi * m.RT * c
    k = 0 if one else 1                                      # the loaded direction
    if load == "u":
        rows.append(strain_row(k)), rhs.append(FINAL["u"] / A)
    else:
        rows.append(stress_row(k)), rhs.append(s - chem)
    if one:
        rows += [strain_row(1), strain_row(2)]
        rhs += [0.0, 0.0]
    else:
        rows.append(stress_row(0)), rhs.append(-chem)
        third = {"strain": (strain_row(2), 0.0), "stress": (stress_row(2), -chem),
                 "axisymmetric": (strain_row(2) - strain_row(0), 0.0)}[g]
        rows.append(third[0]), rhs.append(third[1])
    eps = np.linalg.solve(np.array(rows), np.array(rhs))
    if config["model"] == "finite-strain" and load != "u":      # 1D: the neo-Hookean P_el
        eps = np.array([brentq(lambda e: neo_hookean(1 + e) - (s - chem), -0.5, 1.0), 0.0, 0.0])
    volume = {"1d": A, "strain": A * A, "stress": A * A, "axisymmetric": np.pi * A**2 * A}[g]
    stress = _law(eps, c)
    if config["model"] == "finite-strain":
        stress = np.array([neo_hookean(1 + eps[0]) + chem, np.nan, np.nan])
    return Stationary(c, eps, stress, volume, g)


def displacement(st: Stationary, points: np.ndarray) -> np.ndarray:
    """u at points (n, dim) in m: (n,) in 1D, (n, 2) in 2D."""
    if st.geometry == "1d":
        return st.strain[0] * points[:, 0]
    return points * st.strain[:2]


def voigt(st: Stationary, values: np.ndarray) -> np.ndarray:
    """Principal values in the code's Voigt order (shear 0): (1,) in 1D, (xx, yy, xy) in the
    plane, (rr, zz, rz, θθ) on a body of revolution."""
    if st.geometry == "1d":
        return values[:1]
    if st.geometry == "axisymmetric":
        return np.array([values[0], values[1], 0.0, values[2]])
    return np.array([values[0], values[1], 0.0])


def content(st: Stationary, model: str) -> float:
    """∫ of the conserved content (mol/m², mol/m or mol): c + c0 ε_v (linear),
    (c0 + c)(1 + ε_v) − c0 (the logarithmic rungs), ε_v = tr ε in 3D."""
    c0, ev = MATERIAL.c0, st.strain.sum()
    per_volume = st.c + c0 * ev if model == "linear" else (c0 + st.c) * (1 + ev) - c0
    if model == "finite-strain":
        per_volume = (c0 + st.c) * (1 + st.strain[0]) - c0           # λ = 1 + ε in 1D
    return per_volume * st.volume


def energy(st: Stationary) -> float:
    """½ uᵀK_s u + ½ (RT/c0) cᵀX c of the uniform state: ½ V (λ' (Σ ε)² + 2μ Σ ε²) over the
    strains the mesh carries (λ' = 2λμ/(λ+2μ) in plane stress, ε_3 condensed out), and X
    holds the capacity 1 − χRTc0/(λ+2μ) in plane stress."""
    m = MATERIAL
    lam, carried, capacity = m.lam, st.strain, 1.0
    if st.geometry == "1d":
        carried = st.strain[:1]
    elif st.geometry in ("strain", "stress"):
        carried = st.strain[:2]
    if st.geometry == "stress":
        lam = 2 * m.lam * m.mu / (m.lam + 2 * m.mu)
        capacity = 1 - m.chi * m.RTc0 / (m.lam + 2 * m.mu)
    elastic = 0.5 * st.volume * (lam * carried.sum() ** 2 + 2 * m.mu * (carried**2).sum())
    return elastic + 0.5 * m.RT / m.c0 * capacity * st.c**2 * st.volume


__all__ = ["Stationary", "content", "displacement", "energy", "neo_hookean", "stationary",
           "voigt"]
