"""The model ladder's first rung, derived with sympy from the paper's own definitions.

Yang, Liu & Meng (§2) define the chemical potential of the ions as μ = μ0 + RT ln((c0 + c)/c0),
c the increment of the (true, per current volume) concentration over c0, and linearise it,
∂μ/∂c = RT/(c0 + c) ≈ RT/c0, to reach Eq. (16).  Rung 1 keeps the logarithm and the small-strain
kinematics (volume ratio J = 1 + ε_v).  Its modelling choices, each with its source:

* **Free energy of the ions** per reference volume: the ideal (dilute) solution,
  ψ_ion(N, J) = RT [N ln(N/(J c0)) − N + J c0], N = (c0 + c) J the moles per reference volume
  (Levine, *Physical Chemistry*, ideal solutions; the gel's elastic energy W(ε) is added to it).
  Then μ = ∂ψ/∂N = RT ln((c0 + c)/c0), the paper's definition, and the pressure the ions exert,
  −∂ψ/∂J = RT c, is van 't Hoff's osmotic pressure: σ = C:ε − RT c I, the "swelling"
  convention, *linear in c*: the logarithm leaves the equilibrium row unchanged.
* **Conserved content**: the moles per reference volume, m = N − c0 = (c0 + c)(1 + ε_v) − c0.
  Its linearisation c + c0 ε_v is the content the paper's Eq. (20) conserves; the product c ε_v
  is the one term the linearisation drops.
* **Flux**: J = −L ∇μ with the ideal-solution mobility L = D (c0 + c)/RT (Einstein's relation),
  so J = −D ∇c: the paper's own Fick's law (after Eq. (16)) holds unchanged.  A constant
  mobility L = D c0/RT instead would make the diffusivity D c0/(c0 + c) (not used here).
* **The "printed" convention** (σ = C:ε + RT c I) is not the derivative of any ψ_ion; rung 1
  keeps its sign in the equilibrium row and the same conservation law, as the linear model does.

So the one nonlinear term of rung 1 is ∂_t(c ε_v) in the conservation row:
∂_t[(c0 + c)(1 + ε_v)] = ∇·(D ∇c) (+ source).  Keeping the logarithm in the paper's own route,
Eq. (16) with s = ∂μ/∂c = RT/(c0 + c), gives instead ċ + (c0 + c) ε̇_v = −∇·J: the same c ε̇_v, but
without ċ ε_v, and that form is not the rate of any content (:func:`paper_route_is_not_a_rate`),
so no ion content would be conserved.  Rung 1 takes the conservative form.
"""
from __future__ import annotations

import sympy as sp

c, ev = sp.symbols("c epsilon_v", real=True)
c0, RT = sp.symbols("c0 RT", positive=True)
N, J = sp.symbols("N J", positive=True)


def ion_free_energy() -> sp.Expr:
    """ψ_ion(N, J) = RT [N ln(N/(J c0)) − N + J c0] (J/m³ of reference volume); zero and
    stationary at the reference state N = c0, J = 1."""
    return RT * (N * sp.log(N / (J * c0)) - N + J * c0)


def chemical_potential() -> sp.Expr:
    """μ − μ0 = ∂ψ_ion/∂N, written in the true concentration c0 + c = N/J."""
    return sp.simplify(sp.expand_log(sp.diff(ion_free_energy(), N), force=True)
                       .subs(N, (c0 + c) * J))


def osmotic_pressure() -> sp.Expr:
    """p = −∂ψ_ion/∂J in the true concentration: RT c (van 't Hoff); σ = C:ε − p I."""
    return sp.simplify(-sp.diff(ion_free_energy(), J).subs(N, (c0 + c) * J))


def content() -> sp.Expr:
    """m(c, ε_v) = (c0 + c)(1 + ε_v) − c0 (mol/m³ of reference volume), small strain."""
    return (c0 + c) * (1 + ev) - c0


def linear_content() -> sp.Expr:
    """The first-order part of :func:`content`: c + c0 ε_v, the content of Eq. (20)."""
    return sp.expand(content()).subs(c * ev, 0)


def excess() -> sp.Expr:
    """m − (c + c0 ε_v): what rung 1 adds to the linear model's content (c ε_v)."""
    return sp.expand(content() - linear_content())


def paper_route_is_not_a_rate() -> sp.Expr:
    """The integrability defect of the paper's route with the logarithm kept: ċ + (c0 + c) ε̇_v
    is the rate of a content m(c, ε_v) only if ∂(1)/∂ε_v = ∂(c0 + c)/∂c; returns their
    difference (−1: never)."""
    coefficient_c, coefficient_ev = sp.Integer(1), c0 + c
    return sp.diff(coefficient_c, ev) - sp.diff(coefficient_ev, c)


def generated() -> dict[str, sp.Expr]:
    """What the run-time code evaluates at quadrature points: the excess content and its two
    partial derivatives."""
    e = excess()
    return {"excess": e, "excess_c": sp.diff(e, c), "excess_ev": sp.diff(e, ev)}


# ---------------------------------------------------------------------------------------------
# Rung 2: finite strain in 1D (a layer in uniaxial strain: F = diag(λ, 1, 1), J = λ = 1 + ε)
# ---------------------------------------------------------------------------------------------
eps = sp.Symbol("epsilon", real=True)              # ε = ∂u/∂X, the stretch λ = 1 + ε
lam_s, mu_s = sp.symbols("lam mu", positive=True)  # Lamé's constants (Pa)


def neo_hookean_energy() -> sp.Expr:
    """W(λ) of the compressible neo-Hookean solid, W = μ/2 (I1 − 3) − μ ln J + Λ/2 (ln J)²
    (Holzapfel, *Nonlinear Solid Mechanics*, §6.5), in uniaxial strain: I1 = λ² + 2, J = λ.
    Its small-strain limit is Hooke's law with the same Lamé constants, so Table 1's E and ν
    carry over."""
    stretch = 1 + eps
    return mu_s / 2 * (stretch**2 - 1) - mu_s * sp.log(stretch) + lam_s / 2 * sp.log(stretch) ** 2


def nominal_stress() -> sp.Expr:
    """P_el = dW/dλ (Pa per reference area; the lateral area does not change)."""
    return sp.diff(neo_hookean_energy(), eps)


def nominal_osmotic_stress() -> sp.Expr:
    """∂ψ_ion/∂λ with J = λ, in the true concentration: −RT c, exactly as at small strain."""
    return sp.simplify(sp.diff(ion_free_energy(), J).subs(N, (c0 + c) * J))


def reference_mobility() -> sp.Expr:
    """The factor of D in the nominal flux, Q = −D (1/λ) ∂c/∂X: the current gradient is
    (1/λ) ∂/∂X and the lateral area is unchanged (Fick's law of the paper in the current
    configuration, pulled back)."""
    return 1 / (1 + eps)


def generated_finite() -> dict[str, sp.Expr]:
    """What rung 2 adds to the linear model's rows, pointwise, and its derivatives in ε:
    ``stress_excess`` = P_el − (Λ + 2μ) ε and ``mobility_excess`` = 1/λ − 1."""
    p = nominal_stress() - (lam_s + 2 * mu_s) * eps
    m = reference_mobility() - 1
    return {"stress_excess": p, "stress_excess_d": sp.diff(p, eps),
            "mobility_excess": m, "mobility_excess_d": sp.diff(m, eps)}
