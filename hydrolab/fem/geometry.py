"""The isoparametric map of reference elements onto cells, for all cells at once and any
dimension: x(ξ) = Σ_a N_a(ξ) x_a, with Gauss quadrature."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .contract import contract
from .elements import ELEMENTS, Element
from ..errors import InputError


@dataclass(frozen=True)
class Geometry:
    """Shape functions N (nq, nen), gradients G (n_el, nq, nen, dim) in 1/m (or None), quadrature
    weights times det J, ``wdet`` (n_el, nq) in m^dim, and the quadrature points (n_el, nq,
    dim) in m.  ``axisymmetric``: x is the radius r and ``wdet`` holds 2πr as well (m³, the
    volume of the ring each point stands for), so every integral is over the body of
    revolution."""

    N: np.ndarray
    G: np.ndarray
    wdet: np.ndarray
    points: np.ndarray
    axisymmetric: bool = False

    @property
    def radius(self) -> np.ndarray:
        """r at the quadrature points (n_el, nq) in m (x of an axisymmetric geometry)."""
        return self.points[..., 0]


def determinants(element: Element, coords: np.ndarray, pts: np.ndarray) -> tuple:
    """det J (n_el, nq) of each cell ``coords`` (n_el, nen, dim) at the reference points
    ``pts`` (nq, dim), and where it is not clearly positive (n_el, nq): at or below 1e-12 of
    the cell's extent to the power dim (round-off of a flat cell), the one test the mesh
    checks and the maps of a mesh share."""
    det = det_inv(jacobians(coords, element.dshape(pts)), inverse=False)[0]
    extent = np.ptp(coords, axis=1).max(axis=1)
    return det, det <= 1e-12 * extent[:, None] ** element.dim


def jacobians(coords: np.ndarray, dn: np.ndarray) -> np.ndarray:
    """dx_i/dξ_k (n_el, nq, dim, dim) of cells ``coords`` (n_el, nen, dim) from the reference
    derivatives ``dn`` (nq, nen, dim): one matrix product over the nodes (plain ``einsum``
    takes 30× as long on 4,096 Q9 cells)."""
    return contract("eai,qak->eqik", coords, dn)


def det_inv(jac: np.ndarray, inverse: bool = True) -> tuple:
    """(det J, J⁻¹ or None) of Jacobians ``jac`` (..., d, d): by Cramer's rule for d ≤ 2 (on
    35,000 Q9 cells LAPACK's batched inverse of 2 × 2 matrices takes 10 ms, the formula a
    few hundred µs), by LAPACK for d = 3; J⁻¹ is only meaningful where det J ≠ 0."""
    d = jac.shape[-1]
    if d == 1:
        det = jac[..., 0, 0]
        with np.errstate(divide="ignore"):
            return det, (1.0 / jac if inverse else None)
    if d == 2:
        a, b, c, e = jac[..., 0, 0], jac[..., 0, 1], jac[..., 1, 0], jac[..., 1, 1]
        det = a * e - b * c
        if not inverse:
            return det, None
        inv = np.empty_like(jac)
        with np.errstate(divide="ignore", invalid="ignore"):
            r = 1.0 / det
        inv[..., 0, 0], inv[..., 0, 1] = e * r, -b * r
        inv[..., 1, 0], inv[..., 1, 1] = -c * r, a * r
        return det, inv
    return np.linalg.det(jac), (np.linalg.inv(jac) if inverse else None)


def gradients_of(dn: np.ndarray, inv: np.ndarray) -> np.ndarray:
    """dN_a/dx_i = Σ_k dN_a/dξ_k dξ_k/dx_i (n_el, nq, nen, dim) from ``dn`` (nq, nen, dim)
    and J⁻¹ ``inv`` (n_el, nq, dim, dim): one product per reference direction (a batched
    ``matmul`` of these small matrices takes 4× as long)."""
    out = dn[None, :, :, 0, None] * inv[:, :, None, 0, :]
    for k in range(1, dn.shape[-1]):
        out += dn[None, :, :, k, None] * inv[:, :, None, k, :]
    return out


def geometry(element: Element, coords: np.ndarray, degree: int | None = None,
             rule: tuple | None = None, gradients: bool = True,
             axisymmetric: bool = False) -> Geometry:
    """Map the reference element onto each cell; ``coords`` is (n_el, nen, dim) in m.
    ``rule`` (points (nq, dim), weights (nq,)) replaces the Gauss rule exact to ``degree``;
    ``gradients=False`` leaves ``G`` None (integrals of values only, with rules of many
    points).  ``axisymmetric``: weights times 2πr (the points of Gauss rules lie inside the
    cell, so off the axis r = 0, and no integrand divides by zero).

    Raises InputError naming the first cell whose Jacobian determinant is not positive
    (an inverted or degenerate cell).
    """
    pts, w = element.quadrature(degree) if rule is None else rule
    n, dn = element.shape(pts), element.dshape(pts)              # (nq, nen), (nq, nen, dim)
    jac = jacobians(coords, dn)                                  # dx_i/dξ_k
    det, inv = det_inv(jac, inverse=gradients)
    if np.any(det <= 0):
        bad = int(np.argmax(np.any(det <= 0, axis=1)))
        raise InputError(f"cell {bad}: Jacobian determinant <= 0 (inverted or degenerate "
                         "cell); allowed: cells in the element's orientation, non-degenerate")
    grad = gradients_of(dn, inv) if gradients else None
    points = contract("qa,eai->eqi", n, coords)
    wdet = w[None, :] * det * (2 * np.pi * points[..., 0] if axisymmetric else 1.0)
    return Geometry(n, grad, wdet, points, axisymmetric)


#: what each kind of integral is exact to, in the element's order p (the one table of rules):
#: "matrices" the cell matrices of (33)-(34) and every integral that must match them (the
#: ion content): 2p, the mass matrix on affine cells (the element's default), 2p + 1 on a
#: body of revolution (the weight r: exact for all but the hoop-hoop term); "reduced" the
#: volumetric part under selective integration, 2p − 2; "loads" the volume loads and "errors"
#: the L2 norms of smooth data, 2p + 2; "content" rung 1's excess content (a product of
#: three fields), 3p; "excess" finite strain's integrands (not polynomials), 3p + 2;
#: "facets" tractions, fluxes, membranes and normals, 2p + 1
PURPOSES = ("matrices", "reduced", "loads", "errors", "content", "excess", "facets")


def rule_degree(el, purpose: str, axisymmetric: bool = False) -> int:
    """The polynomial degree the rule for ``purpose`` (:data:`PURPOSES`) integrates exactly
    on ``el``'s cells (on its facets for "facets": there ``el`` is the facet element)."""
    p = el.order
    table = {"matrices": 2 * p + (1 if axisymmetric else 0), "reduced": 2 * p - 2,
             "loads": 2 * p + 2, "errors": 2 * p + 2, "content": 3 * p, "excess": 3 * p + 2,
             "facets": 2 * p + 1}
    if purpose not in table:
        raise InputError(f"purpose = {purpose!r} is out of range: allowed one of {PURPOSES}")
    return table[purpose]


def facet_geometry(facet: str, coords: np.ndarray, degree: int | None = None,
                   axisymmetric: bool = False):
    """Shape functions (nq, nfn), weights times the facet measure (n_f, nq) in m^(dim−1), and
    points (n_f, nq, dim) on facets ``coords`` (n_f, nfn, dim) of the facet element ``facet``
    ("point": weight 1; "line2"/"line3": |dx/dξ| Gauss weights, exact to ``degree``, default
    2·order + 1; ``axisymmetric``: times 2πr, m², the area of the ring)."""
    el = ELEMENTS[facet]
    if el.reference == "point":
        return np.ones((1, 1)), np.ones((coords.shape[0], 1)), coords.copy()
    pts, w = el.quadrature(rule_degree(el, "facets") if degree is None else degree)
    n, dn = el.shape(pts), el.dshape(pts)[..., 0]
    tangent = np.einsum("fai,qa->fqi", coords, dn)
    points = np.einsum("qa,fai->fqi", n, coords)
    ring = 2 * np.pi * points[..., 0] if axisymmetric else 1.0
    return n, w[None, :] * np.linalg.norm(tangent, axis=-1) * ring, points


def congruent_cells(coords: np.ndarray) -> np.ndarray:
    """``coords`` (n_el, nen, dim), or its first cell alone (1, nen, dim) when every cell is a
    translate of it (uniform structured meshes): its element matrices then serve all."""
    rel = coords - coords[:, :1]
    size = np.abs(rel[0]).max()
    return coords[:1] if np.abs(rel - rel[:1]).max() <= 1e-12 * size else coords
