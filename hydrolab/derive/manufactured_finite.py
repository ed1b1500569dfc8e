"""Rung 2's manufactured data (finite strain) for the 2D manufactured fields, with sympy.

The exact fields are those of the linear model's solutions: the plane fields of
:func:`hydrolab.derive.manufactured.fields` and the body of revolution's of
:func:`hydrolab.derive.axisymmetric.fields` (x = R, y = Z there).  Only the loads differ:
here they make the fields solve rung 2 of the model ladder, the gel at finite strain.

The derivation is written out from the Cauchy stress, a route of its own: the run-time laws
(:mod:`hydrolab.derive.finite`) differentiate the strain energy instead, so a slip in either
shows as a stalled convergence.  Reference coordinates X = (x, y), displacement u = (u_x, u_y),

    F = I + ∂u/∂X  (3 × 3),  F_zz = 1 in plane strain,  F_θθ = 1 + u_r/R on a body of revolution,
    J = det F,  B = F Fᵀ.

* **Stress.**  The compressible neo-Hookean solid W = μ/2 (I1 − 3) − μ ln J + Λ/2 (ln J)² has the
  Cauchy stress σ_el = (μ (B − I) + Λ ln J I)/J (Holzapfel, *Nonlinear Solid Mechanics*, 2000,
  §6.5); the ions add van 't Hoff's pressure with the convention's sign, χ RT c I, c the
  true concentration increment.  The first Piola stress is the Piola transform
  P = J σ F⁻ᵀ (Holzapfel ch. 3), σ = σ_el + χ RT c I.
* **Content** per reference volume: (c0 + c) J − c0 (c per current volume, J dV = dv).
* **Flux** per reference area: Fick's law q = −D ∇_x c in the current configuration, pulled back
  by Nanson's formula n da = J F⁻ᵀ N dA (Holzapfel ch. 2): Q = J F⁻¹ q = −D J F⁻¹ F⁻ᵀ ∇_X c
  (∇_x c = F⁻ᵀ ∇_X c).  Its out-of-plane entry is zero (F block diagonal, ∂c/∂z = 0).

The data, per reference volume or area (dead loads):

* body force b = −Div P over the in-plane rows; in plane strain Div P_i = ∂P_iX/∂X + ∂P_iY/∂Y.
  On a body of revolution the divergence in cylindrical reference coordinates (R, Θ, Z) of the
  two-point tensor P = P_iJ e_i ⊗ E_J, with θ = Θ (no torsion), follows from
  ∂e_r/∂Θ = e_θ, ∂e_θ/∂Θ = −e_r and the same for E_R, E_Θ:
      (Div P)_r = ∂P_rR/∂R + ∂P_rZ/∂Z + (P_rR − P_θΘ)/R,
      (Div P)_z = ∂P_zR/∂R + ∂P_zZ/∂Z + P_zR/R,
  the finite-strain counterpart of the cylindrical equilibrium of :mod:`.axisymmetric`;
* ion source s = ∂_t ((c0 + c) J − c0) + Div Q, with Div Q = ∂Q_X/∂X + ∂Q_Y/∂Y (+ Q_R/R on a
  body of revolution);
* the top traction P·N, N = +y: (P_xy, P_yy); the right outward flux Q·N, N = +x: Q_x.

The expressions hold logarithms and quotients of trigonometric terms: they are returned as
derived, not simplified (sympy would take minutes).  :func:`data` names them
``finite_<load>_strain`` (plane strain) and ``finite_<load>_axi`` (body of revolution), with
the loads of :mod:`.manufactured`: ``fx``, ``fy``, ``source``, ``top_tx``, ``top_ty``,
``right_flux``.
"""
from __future__ import annotations

import sympy as sp

from . import axisymmetric, manufactured
from ..errors import InputError
from .manufactured import LAM, MU, RT, D, c0, chi, t, x, y

#: the geometries of the data and their suffixes
GEOMETRIES = {"strain": "strain", "axisymmetric": "axi"}


def deformation_gradient(f: dict, geometry: str) -> sp.Matrix:
    """F = I + ∂u/∂X (3 × 3) of the fields ``f``: F_zz = 1 in plane strain, 1 + u_r/R on a body
    of revolution (x = R, the hoop stretch)."""
    ux, uy = f["ux"], f["uy"]
    hoop = sp.Integer(1) if geometry == "strain" else 1 + ux / x
    return sp.Matrix([[1 + sp.diff(ux, x), sp.diff(ux, y), 0],
                      [sp.diff(uy, x), 1 + sp.diff(uy, y), 0],
                      [0, 0, hoop]])


def _det_and_inverse(f: sp.Matrix) -> tuple[sp.Expr, sp.Matrix]:
    """J = det F and F⁻¹ of F's block form (in-plane 2 × 2 block, out-of-plane entry), written
    out: the general routines would try to cancel the trigonometric quotients."""
    planar = f[0, 0] * f[1, 1] - f[0, 1] * f[1, 0]
    inv = sp.Matrix([[f[1, 1] / planar, -f[0, 1] / planar, 0],
                     [-f[1, 0] / planar, f[0, 0] / planar, 0],
                     [0, 0, 1 / f[2, 2]]])
    return planar * f[2, 2], inv


def cauchy_stress(f: sp.Matrix, c: sp.Expr) -> sp.Matrix:
    """σ = (μ (B − I) + Λ ln J I)/J + χ RT c I (Pa), B = F Fᵀ (Holzapfel §6.5)."""
    j, _ = _det_and_inverse(f)
    eye = sp.eye(3)
    return (MU * (f * f.T - eye) + LAM * sp.log(j) * eye) / j + chi * RT * c * eye


def nominal_stress(f: sp.Matrix, c: sp.Expr) -> sp.Matrix:
    """P = J σ F⁻ᵀ (Pa per reference area), the Piola transform of :func:`cauchy_stress`."""
    j, inv = _det_and_inverse(f)
    return j * cauchy_stress(f, c) * inv.T


def nominal_flux(f: sp.Matrix, c: sp.Expr) -> sp.Matrix:
    """Q = −D J F⁻¹ F⁻ᵀ ∇_X c (mol/(m² s) per reference area), its in-plane entries."""
    j, inv = _det_and_inverse(f)
    grad = sp.Matrix([sp.diff(c, x), sp.diff(c, y), 0])
    return (-D * j * inv * inv.T * grad)[:2, 0]


def loads(f: dict, geometry: str) -> dict[str, sp.Expr]:
    """Body force, ion source, top traction and right outward flux of rung 2 (module
    docstring) for the fields ``f`` in ``geometry`` ("strain" or "axisymmetric")."""
    if geometry not in GEOMETRIES:
        raise InputError(f"geometry = {geometry!r} is out of range: allowed one of {tuple(GEOMETRIES)}")
    c = f["c"]
    fg = deformation_gradient(f, geometry)
    j, _ = _det_and_inverse(fg)
    p = nominal_stress(fg, c)
    q = nominal_flux(fg, c)
    div_p = [sp.diff(p[i, 0], x) + sp.diff(p[i, 1], y) for i in (0, 1)]
    div_q = sp.diff(q[0], x) + sp.diff(q[1], y)
    if geometry == "axisymmetric":                    # the cylindrical terms (module docstring)
        div_p = [div_p[0] + (p[0, 0] - p[2, 2]) / x, div_p[1] + p[1, 0] / x]
        div_q = div_q + q[0] / x
    return {"fx": -div_p[0], "fy": -div_p[1], "source": sp.diff((c0 + c) * j - c0, t) + div_q,
            "top_tx": p[0, 1], "top_ty": p[1, 1], "right_flux": q[0]}


def fields(geometry: str) -> dict[str, sp.Expr]:
    """The exact fields of ``geometry``: :mod:`.manufactured`'s or :mod:`.axisymmetric`'s."""
    return manufactured.fields() if geometry == "strain" else axisymmetric.fields()


def data() -> dict[str, sp.Expr]:
    """Rung 2's loads, ``finite_<load>_<suffix>`` (suffix ``strain`` or ``axi``, see
    :data:`GEOMETRIES`); the exact fields are those of :mod:`.manufactured` and
    :mod:`.axisymmetric` (``generated_mms.py`` and ``generated_mms_axi.py``)."""
    out = {}
    for geometry, suffix in GEOMETRIES.items():
        out.update({f"finite_{name}_{suffix}": e for name, e in loads(fields(geometry), geometry).items()})
    return out


__all__ = ["GEOMETRIES", "cauchy_stress", "data", "deformation_gradient", "fields", "loads",
           "nominal_flux", "nominal_stress"]
