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

Rung 2 (``model = "finite-strain"``) in 2D is derived the same way at finite strain, in the
principal stretches λ_i = 1 + ε_i, from the compressible neo-Hookean gel's Cauchy stress
(W = μ/2 (I_1 − 3) − μ ln J + Λ/2 (ln J)², Holzapfel §6.5, and the osmotic Cauchy stress
χ RT c I) alone:

    σ_i = (μ (λ_i² − 1) + Λ ln J) / J + χ RT c,    J = λ_1 λ_2 λ_3,

the loads being dead loads on the reference configuration: along the loaded direction the
nominal stress P_2 = σ_2 J / λ_2 = S (traction, plate: S per reference area; pressure:
−p), or λ_2 = 1 + δ / A, or σ_2 = 0 (a concentration load); σ_1 = 0 on the free side; and
λ_3 = 1 in plane strain, λ_3 = λ_1 on a body of revolution (the hoop stretch (R + u_r)/R of
u_r = (λ_1 − 1) R).  The two equations in (λ_1, λ_2) are solved by scipy's ``fsolve`` from
the linear state.  The strain is then λ_i − 1 (the symmetric part of ∂u/∂X of the homogeneous
deformation), the stress the Cauchy stress, the content ((c0 + c) J − c0) V_ref.  (Free
swelling in plane strain has an equilibrium only while |χ| RT c stays below about μ: the
biaxial neo-Hookean Cauchy stress is bounded; the scenario's loads are far below it.)  Rung 2
in 1D keeps its uniaxial path (:func:`neo_hookean`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, fsolve

from .scenario import A, FINAL, MATERIAL


@dataclass(frozen=True)
class Stationary:
    """The uniform stationary state: c (mol/m³), principal strains (3,) and stresses (3,)
    (Pa: the Cauchy stress), the volume V (m in 1D, m² per unit thickness in 2D, m³ for a
    body of revolution; of the reference configuration), and the nominal stresses (3,) (Pa:
    force per reference area, the reactions' and the dead loads'; the Cauchy stress but at
    finite strain in 2D)."""

    c: float
    strain: np.ndarray
    stress: np.ndarray
    volume: float
    geometry: str
    nominal: np.ndarray = None

    def __post_init__(self):
        if self.nominal is None:
            object.__setattr__(self, "nominal", self.stress)


def neo_hookean(stretch: float) -> float:
    """P_el (Pa) of the compressible neo-Hookean solid W = μ/2 (I_1 − 3) − μ ln J + λ/2 (ln J)²
    in uniaxial strain (J = stretch): μ (λ_s − 1/λ_s) + λ ln(λ_s) / λ_s (Holzapfel,
    *Nonlinear Solid Mechanics*, §6.5), rung 2's law."""
    m = MATERIAL
    return m.mu * (stretch - 1 / stretch) + m.lam * np.log(stretch) / stretch


def _law(eps: np.ndarray, c: float) -> np.ndarray:
    m = MATERIAL
    return m.lam * eps.sum() + 2 * m.mu * eps + m.chi * m.RT * c


def cauchy_tensor(material, f: np.ndarray, c) -> np.ndarray:
    """Rung 2's Cauchy stress (..., 3, 3) (Pa) at deformation gradients f (..., 3, 3) and
    concentrations c (...) mol/m³: the compressible neo-Hookean gel's
    (μ (B − I) + Λ ln J I) / J, B = F Fᵀ, J = det F, and the osmotic χ RT c I."""
    m, eye = material, np.eye(3)
    j = np.linalg.det(f)[..., None, None]
    b = f @ np.swapaxes(f, -1, -2)
    return (m.mu * (b - eye) + m.lam * np.log(j) * eye) / j \
        + (m.chi * m.RT * np.asarray(c, dtype=float))[..., None, None] * eye


def cauchy(stretches: np.ndarray, c: float) -> np.ndarray:
    """The principal Cauchy stresses (3,) (Pa) of rung 2 at principal stretches (3,):
    :func:`cauchy_tensor` along B's principal axes, (μ (λ_i² − 1) + Λ ln J) / J + χ RT c."""
    return np.diagonal(cauchy_tensor(MATERIAL, np.diag(np.asarray(stretches, dtype=float)), c))


def finite_plane(geometry: str, load: str, c: float, s: float, start: np.ndarray) -> np.ndarray:
    """The principal stretches (3,) of rung 2's uniform state in plane strain (λ_3 = 1) or
    on a body of revolution (λ_3 = λ_1): σ_1 = 0, and along 2 the nominal stress
    σ_2 J / λ_2 = s, or λ_2 = 1 + δ/A for a prescribed displacement (``s`` then unused);
    ``start``: the linear strains (3,)."""
    m = MATERIAL
    axi = geometry == "axisymmetric"
    stretches = lambda x: np.array([x[0], x[1], x[0] if axi else 1.0])

    def residual(x):
        lam = stretches(x)
        sig = cauchy(lam, c)
        loaded = lam[1] - 1 - FINAL["u"] / A if load == "u" else \
            (sig[1] * lam.prod() / lam[1] - s) / m.mu
        return [sig[0] / m.mu, loaded]

    x, _, _, message = fsolve(residual, 1 + np.asarray(start)[:2], xtol=1e-14, full_output=True)
    if np.abs(residual(x)).max() > 1e-12:                     # 5e-7 Pa
        raise ArithmeticError(f"rung 2's stationary state ({geometry}, {load}): {message}")
    return stretches(x)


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
    volume = {"1d": A, "strain": A * A, "stress": A * A, "axisymmetric": np.pi * A**2 * A}[g]
    if config["model"] == "finite-strain" and not one:          # 2D: the principal stretches
        stretches = finite_plane(g, load, c, s, eps)
        stress = cauchy(stretches, c)
        return Stationary(c, stretches - 1, stress, volume, g,
                          nominal=stress * stretches.prod() / stretches)
    if config["model"] == "finite-strain" and load != "u":      # 1D: the neo-Hookean P_el
        eps = np.array([brentq(lambda e: neo_hookean(1 + e) - (s - chem), -0.5, 1.0), 0.0, 0.0])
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
    """∫ of the conserved content (mol/m², mol/m or mol) over the reference volume:
    c + c0 ε_v (linear), (c0 + c)(1 + ε_v) − c0 (rung 1), ε_v = tr ε in 3D;
    (c0 + c) J − c0 (rung 2), J = Π (1 + ε_i) the product of the principal stretches (in 1D
    the one stretch)."""
    c0, ev = MATERIAL.c0, st.strain.sum()
    per_volume = st.c + c0 * ev if model == "linear" else (c0 + st.c) * (1 + ev) - c0
    if model == "finite-strain":
        per_volume = (c0 + st.c) * np.prod(1 + st.strain) - c0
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


__all__ = ["Stationary", "cauchy", "cauchy_tensor", "content", "displacement", "energy", "finite_plane",
           "neo_hookean", "stationary", "voigt"]
