"""Constitutive cases: the isotropic law σ = λ tr(ε) I + 2μ ε + χ RT c I (Eqs. (14)-(15),
(19)) reduced to the strains a mesh carries.

Each case gives, in Voigt notation, the elasticity matrix C (Pa), the chemical-stress
direction m (σ = C ε + χ RT β c m), the coupling factor β and the capacity factor (the part of
the volume strain c + c0 ε_v that the in-plane strains do not carry).

* ``uniaxial``: a 1D layer in uniaxial strain (ε_yy = ε_zz = 0): C = [λ+2μ], m = [1].
* ``plane-strain``: ε_zz = 0: C(λ, μ) on (ε_xx, ε_yy, 2ε_xy), m = (1, 1, 0).
* ``plane-stress``: σ_zz = 0 condenses ε_zz = −(λ tr ε + χRTc)/(λ+2μ) out of the 3D law:
  λ* = 2λμ/(λ+2μ) in C, β = 2μ/(λ+2μ) on both coupling blocks, and the capacity
  1 − χRTc0/(λ+2μ) (derived in ``05_fe_2d``; Hughes, *The Finite Element Method*, §2.7).
* ``axisymmetric``: a body of revolution in (r, z) = (x, y), u_θ = 0: the strains
  (ε_rr, ε_zz, 2ε_rz, ε_θθ), ε_θθ = u_r / r the hoop strain, C(λ, μ) the 3D law on them,
  m = (1, 1, 0, 1) (Zienkiewicz & Taylor, *The Finite Element Method*, vol. 1, §6.3).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .material import Material
from ..errors import InputError


@dataclass(frozen=True)
class Case:
    """A constitutive case: ``dim`` displacement components, ``trace`` (n_voigt,) the Voigt
    vector m of the identity, and ``plane_stress`` whether σ_zz = 0 is condensed."""

    name: str
    dim: int
    trace: tuple
    plane_stress: bool = False
    axisymmetric: bool = False

    def factors(self, material: Material) -> tuple[np.ndarray, float, float]:
        """C (n_voigt, n_voigt) in Pa, coupling factor β and capacity factor."""
        m = material
        lam, mu = m.lam, m.mu
        beta, capacity = 1.0, 1.0
        if self.plane_stress:
            beta = 2 * mu / (lam + 2 * mu)
            capacity = 1.0 - m.chi * m.RTc0 / (lam + 2 * mu)
            lam = 2 * lam * mu / (lam + 2 * mu)
        if self.dim == 1:
            return np.array([[lam + 2 * mu]]), beta, capacity
        c = np.array([[lam + 2 * mu, lam, 0.0], [lam, lam + 2 * mu, 0.0], [0.0, 0.0, mu]])
        if self.axisymmetric:                  # the hoop strain, last: (rr, zz, rz, θθ)
            c = np.block([[c, np.array([[lam], [lam], [0.0]])], [np.array([[lam, lam, 0.0, lam + 2 * mu]])]])
        return c, beta, capacity

    def continuum_modulus(self, material: Material) -> tuple[float, str]:
        """The modulus a body free of constraints leaves in this case, and its name: the
        continuum storage is 1 − χRTc0/modulus (for the messages of the well-posedness
        guard, which itself judges the discrete problem)."""
        m = material
        return {"uniaxial": (m.oedometric, "λ+2μ"), "plane-strain": (m.plane_strain_bulk, "λ+μ"),
                "plane-stress": (m.bulk, "K = λ+2μ/3"),
                "axisymmetric": (m.bulk, "K = λ+2μ/3")}[self.name]


CASES = {c.name: c for c in (Case("uniaxial", 1, (1.0,)), Case("plane-strain", 2, (1.0, 1.0, 0.0)),
                             Case("plane-stress", 2, (1.0, 1.0, 0.0), plane_stress=True),
                             Case("axisymmetric", 2, (1.0, 1.0, 0.0, 1.0), axisymmetric=True))}
PLANES = {"strain": "plane-strain", "stress": "plane-stress", "axisymmetric": "axisymmetric"}


def case_for(dim: int, plane: str | None) -> Case:
    """The case of a ``dim``-dimensional mesh: "uniaxial" in 1D (``plane`` None), and
    "plane-strain", "plane-stress" or "axisymmetric" in 2D (``plane`` "strain", the default,
    "stress" or "axisymmetric": x is the radius r, y the axis z).

    >>> case_for(2, "stress").name, case_for(1, None).dim
    ('plane-stress', 1)
    """
    if dim == 1:
        if plane is not None:
            raise InputError(f"plane = {plane!r} is out of range for a 1D mesh: allowed None "
                             "(uniaxial strain)")
        return CASES["uniaxial"]
    plane = "strain" if plane is None else plane
    if plane not in PLANES:
        raise InputError(f"plane = {plane!r} is out of range: allowed one of {sorted(PLANES)}")
    return CASES[PLANES[plane]]
