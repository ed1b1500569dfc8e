"""Material constants of the hydrogel (Table 1 of Yang, Liu & Meng) and derived moduli.

All values are SI: Pa, m²/s, mol/m³, K, J/(mol K).  The paper's kmol/m³ equals mol/L,
so its c0 = 0.159 kmol/m³ is 159 mol/m³ here.
"""
from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from ..errors import InputError

#: Names of the two sign conventions of the chemical term in the stress.
#: ``"swelling"``: σ = C:ε − RT c I (a rise of c swells a free body; the paper's figures).
#: ``"printed"``:  σ = C:ε + RT c I (as printed in Eqs. (19), (26), (31); a rise of c shrinks).
CONVENTIONS = {"swelling": -1.0, "printed": +1.0}

GAS_CONSTANT = 8.314  # J/(mol K), Table 1
#: a storage at or below this is refused: the bound itself is ill posed (round-off makes it
#: 1e-16 rather than 0)
STORAGE_TOLERANCE = 1e-9


def _require(name: str, value: float, ok: bool, allowed: str) -> None:
    if not ok:
        raise InputError(f"{name} = {value!r} is out of range: allowed {allowed}")


def _real(value) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool) and math.isfinite(value)


def _positive(name: str, value: float) -> None:
    _require(name, value, _real(value) and value > 0, "a finite number > 0")


@dataclass(frozen=True)
class Material:
    """Linear chemo-mechanical hydrogel, Eqs. (14)-(15) with H_ij = ±RT δ_ij, s = RT/c0.

    Parameters
    ----------
    E : Young's modulus (Pa).
    nu : Poisson's ratio, in (-1, 0.5).
    D : ion diffusivity (m²/s).
    c0 : reference ion concentration (mol/m³).
    T : absolute temperature (K).
    R : gas constant (J/(mol K)).
    convention : ``"swelling"`` (default) or ``"printed"``, see :data:`CONVENTIONS`.

    >>> m = Material()
    >>> round(m.RTc0 / 1e6, 3)          # RT c0 in MPa
    0.394
    >>> m.chi                            # sign of the chemical term in σ
    -1.0
    """

    E: float = 1.08e6
    nu: float = 0.1
    D: float = 4.9e-10
    c0: float = 159.0
    T: float = 298.0
    R: float = GAS_CONSTANT
    convention: str = "swelling"

    def __post_init__(self) -> None:
        for name in ("E", "D", "c0", "T", "R"):
            _positive(name, getattr(self, name))
        nu = self.nu
        _require("nu", nu, _real(nu) and -1.0 < nu < 0.5, "-1 < nu < 0.5")
        _require("convention", self.convention, self.convention in CONVENTIONS,
                 f"one of {sorted(CONVENTIONS)}")

    @property
    def lam(self) -> float:
        """Lamé's first parameter λ = Eν/((1+ν)(1−2ν)) (Pa)."""
        return self.E * self.nu / ((1 + self.nu) * (1 - 2 * self.nu))

    @property
    def mu(self) -> float:
        """Shear modulus μ = E/(2(1+ν)) (Pa)."""
        return self.E / (2 * (1 + self.nu))

    @property
    def oedometric(self) -> float:
        """Constrained (uniaxial-strain) modulus λ + 2μ (Pa)."""
        return self.lam + 2 * self.mu

    @property
    def swelling_strain(self) -> float:
        """−χ RT c0 / (λ + 2μ): the strain per unit of c/c0 of a layer in uniaxial strain free
        of load (σ = (λ+2μ) ε + χ RT c = 0), so its storage S = 1 + this (:meth:`storage`); the
        coupling the monotonicity bounds and Newton's displacement scale read."""
        return -self.chi * self.RTc0 / self.oedometric

    @property
    def plane_strain_bulk(self) -> float:
        """λ + μ (Pa): the modulus a plane-strain plate free in its plane leaves."""
        return self.lam + self.mu

    @property
    def bulk(self) -> float:
        """Bulk modulus K = λ + 2μ/3 (Pa): the modulus a body free in all directions leaves."""
        return self.lam + 2 * self.mu / 3

    @property
    def RT(self) -> float:
        """RT (J/mol); the coupling coefficient of Eq. (14) is H = χ RT."""
        return self.R * self.T

    @property
    def RTc0(self) -> float:
        """RT c0 (Pa): the stress scale of the chemical term."""
        return self.RT * self.c0

    @property
    def chi(self) -> float:
        """Sign χ of the chemical term: σ = C:ε + χ RT c I (−1 swelling, +1 printed)."""
        return CONVENTIONS[self.convention]

    def storage(self, modulus: float) -> float:
        """Dimensionless storage S = 1 − χ RT c0 / modulus of the reduced diffusion equation.

        In uniaxial strain ``modulus`` is λ + 2μ and S ċ = D c'' (see ``02_governing``).
        """
        return 1.0 - self.chi * self.RTc0 / modulus

    def effective_diffusivity(self, modulus: float | None = None, scene: str | None = None) -> float:
        """D / S (m²/s); ``modulus`` defaults to λ + 2μ (uniaxial strain); ``scene`` names it
        in the error message."""
        if modulus is None:
            modulus, scene = self.oedometric, "uniaxial strain (λ+2μ)"
        self.check_well_posed(modulus, scene or "given modulus")
        return self.D / self.storage(modulus)

    def check_well_posed(self, modulus: float, scene: str = "uniaxial strain (λ+2μ)") -> None:
        """Refuse the "printed" convention when RT c0 ≥ the modulus the scene leaves.

        Raises
        ------
        InputError
            If the storage S = 1 − χ RT c0/modulus is not above :data:`STORAGE_TOLERANCE`.
        """
        if self.storage(modulus) <= STORAGE_TOLERANCE:
            raise InputError(
                f"ill-posed: convention='{self.convention}' needs RT*c0 < modulus of the scene "
                f"({scene}); RT*c0 = {self.RTc0:.6g} Pa, modulus = {modulus:.6g} Pa. "
                "Lower c0 or T, raise E, or use convention='swelling'.")
