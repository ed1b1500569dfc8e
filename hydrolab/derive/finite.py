"""Rung 2 of the model ladder in the plane and on a body of revolution, derived with sympy.

The gel at finite strain (the 1D layer's rung 2, :mod:`.ladder`, without its uniaxial
restriction).  Reference coordinates X, displacement u, deformation gradient F = I + H with
H = ∂u/∂X; in plane strain and on a body of revolution F has the block form

    F = [[1 + h11, h12, 0], [h21, 1 + h22, 0], [0, 0, 1 + h33]],

h33 = 0 in plane strain and h33 = u_r / R (the hoop stretch minus one) on a body of revolution
(indices 1, 2 are x, y or r, z).  The five components (h11, h12, h21, h22, h33) are what the
code computes at a quadrature point; everything below is a function of them, of the true
concentration increment c (mol/m³) and of its reference gradient g = ∇_X c (mol/m⁴):

* **Elastic energy**: the compressible neo-Hookean solid, W = μ/2 (I1 − 3) − μ ln J + Λ/2 (ln J)²,
  I1 = tr FᵀF, J = det F (Holzapfel, *Nonlinear Solid Mechanics*, §6.5); its small-strain limit is
  Hooke's law with the same Lamé constants Λ, μ, so Table 1's E and ν carry over.
  First Piola stress P_el = ∂W/∂F.
* **Osmotic stress**: −∂ψ_ion/∂F = −(∂ψ_ion/∂J) cof F = −RT c cof F (cof F = J F⁻ᵀ) with the
  ions' ideal-solution energy of :mod:`.ladder`; its Cauchy stress is −RT c I, van 't Hoff's
  pressure, exactly.  With the sign χ of the convention (−1 "swelling", +1 "printed", which
  derives from no energy and keeps its sign, as on the lower rungs): χ RT c cof F.
* **Content** per reference volume: (c0 + c) J − c0.
* **Flux**: Fick's law of the paper in the current configuration, q = −D ∇_x c (rung 1's
  mobility L = D (c0 + c)/RT), pulled back to the reference: Q = J F⁻¹ q = −D J C⁻¹ g,
  C = FᵀF (Holzapfel §2.6, Nanson's formula); in-plane only, the 2 × 2 block of J C⁻¹.

The linear model keeps of each its first-order part: σ_lin = Λ tr ε I + 2μ ε + χ RT c I with
ε = sym H, the content c + c0 tr H, the flux −D g.  The run-time code adds to the linear
model's rows the **excesses** (rung 2 minus linear), pointwise, and their derivatives:
``stress`` P_el + χ RT c cof F − σ_lin (five components, in H's order), ``content``,
``flux`` (J C⁻¹ − I) g (times D: the diffusion row's excess, as −Q − D g).
"""
from __future__ import annotations

import sympy as sp

H_NAMES = ("h11", "h12", "h21", "h22", "h33")
h11, h12, h21, h22, h33 = H = sp.symbols(H_NAMES, real=True)
c, g1, g2 = sp.symbols("c g1 g2", real=True)
lam, mu, c0 = sp.symbols("lam mu c0", positive=True)
chirt = sp.Symbol("chirt", real=True)                 # χ RT (J/mol)
ARGS = H + (c, g1, g2, lam, mu, chirt, c0)


def deformation_gradient() -> sp.Matrix:
    """F (3 × 3) of the block form of the module docstring."""
    return sp.Matrix([[1 + h11, h12, 0], [h21, 1 + h22, 0], [0, 0, 1 + h33]])


def _components(m: sp.Matrix) -> list:
    """The five components of a 3 × 3 matrix of F's block form, in H's order."""
    return [m[0, 0], m[0, 1], m[1, 0], m[1, 1], m[2, 2]]


def neo_hookean_energy() -> sp.Expr:
    """W(F) (J/m³ of reference volume)."""
    f = deformation_gradient()
    j = f.det()
    return mu / 2 * ((f.T * f).trace() - 3) - mu * sp.log(j) + lam / 2 * sp.log(j) ** 2


def nominal_stress() -> list:
    """P_el = ∂W/∂F (Pa), the five components."""
    w = neo_hookean_energy()
    return [sp.diff(w, h) for h in H]


def osmotic_stress() -> list:
    """χ RT c cof F (Pa), the five components: the ions' part of the first Piola stress."""
    f = deformation_gradient()
    return [chirt * c * x for x in _components(f.det() * f.inv().T)]


def linear_stress() -> list:
    """σ_lin = Λ tr ε I + 2μ ε + χ RT c I (Pa), ε = sym H, the five components (the 12 and 21
    entries both the shear stress: δH : σ_lin = δε : σ_lin)."""
    tr = h11 + h22 + h33
    shear = mu * (h12 + h21)
    return [lam * tr + 2 * mu * h11 + chirt * c, shear, shear,
            lam * tr + 2 * mu * h22 + chirt * c, lam * tr + 2 * mu * h33 + chirt * c]


def content() -> sp.Expr:
    """(c0 + c) J − c0 (mol per m³ of reference volume)."""
    return (c0 + c) * deformation_gradient().det() - c0


def mobility() -> sp.Matrix:
    """J C⁻¹, its in-plane 2 × 2 block: the nominal flux is −D J C⁻¹ g."""
    f = deformation_gradient()
    return (f.det() * (f.T * f).inv())[:2, :2]


def excesses() -> dict:
    """Rung 2 minus the linear model, pointwise: ``stress`` (5), ``content`` (scalar),
    ``flux`` (2) = (J C⁻¹ − I) g."""
    stress = [a + b - s for a, b, s in zip(nominal_stress(), osmotic_stress(), linear_stress())]
    lin_content = c + c0 * (h11 + h22 + h33)
    flux = (mobility() - sp.eye(2)) * sp.Matrix([g1, g2])
    return {"stress": stress, "content": content() - lin_content, "flux": list(flux)}


def generated() -> dict:
    """What the run-time code evaluates, name → list of expressions (row-major for matrices):
    the excesses and their derivatives in H (``*_dh``), c (``*_dc``) and g (``flux_dg``)."""
    ex = excesses()
    s, e, q = ex["stress"], ex["content"], ex["flux"]
    return {"stress": s, "stress_dh": [sp.diff(a, h) for a in s for h in H],
            "stress_dc": [sp.diff(a, c) for a in s],
            "content": [e], "content_dh": [sp.diff(e, h) for h in H], "content_dc": [sp.diff(e, c)],
            "flux": q, "flux_dh": [sp.diff(a, h) for a in q for h in H],
            "flux_dg": [sp.diff(a, g) for a in q for g in (g1, g2)]}


#: the shape of each generated array after the point axes
SHAPES = {"stress": (5,), "stress_dh": (5, 5), "stress_dc": (5,), "content": (), "content_dh": (5,),
          "content_dc": (), "flux": (2,), "flux_dh": (2, 5), "flux_dg": (2, 2)}
