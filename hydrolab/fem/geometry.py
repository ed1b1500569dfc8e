"""The isoparametric map of reference elements onto cells, for all cells at once and any
dimension: x(ξ) = Σ_a N_a(ξ) x_a, with Gauss quadrature."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .elements import ELEMENTS, Element


@dataclass(frozen=True)
class Geometry:
    """Shape functions N (nq, nen), gradients G (n_el, nq, nen, dim) in 1/m (or None), quadrature
    weights times det J, ``wdet`` (n_el, nq) in m^dim, and the quadrature points (n_el, nq,
    dim) in m."""

    N: np.ndarray
    G: np.ndarray
    wdet: np.ndarray
    points: np.ndarray


def geometry(element: Element, coords: np.ndarray, degree: int | None = None,
             rule: tuple | None = None, gradients: bool = True) -> Geometry:
    """Map the reference element onto each cell; ``coords`` is (n_el, nen, dim) in m.
    ``rule`` (points (nq, dim), weights (nq,)) replaces the Gauss rule exact to ``degree``;
    ``gradients=False`` leaves ``G`` None (integrals of values only, with rules of many
    points).

    Raises ValueError naming the first cell whose Jacobian determinant is not positive
    (an inverted or degenerate cell).
    """
    pts, w = element.quadrature(degree) if rule is None else rule
    n, dn = element.shape(pts), element.dshape(pts)              # (nq, nen), (nq, nen, dim)
    jac = np.einsum("eai,qak->eqik", coords, dn)                 # dx_i/dξ_k
    det = np.linalg.det(jac)
    if np.any(det <= 0):
        bad = int(np.argmax(np.any(det <= 0, axis=1)))
        raise ValueError(f"cell {bad}: Jacobian determinant <= 0 (inverted or degenerate "
                         "cell); allowed: cells in the element's orientation, non-degenerate")
    grad = np.einsum("qak,eqki->eqai", dn, np.linalg.inv(jac)) if gradients else None
    return Geometry(n, grad, w[None, :] * det, np.matmul(n, coords))


def facet_geometry(facet: str, coords: np.ndarray, degree: int | None = None):
    """Shape functions (nq, nfn), weights times the facet measure (n_f, nq) in m^(dim−1), and
    points (n_f, nq, dim) on facets ``coords`` (n_f, nfn, dim) of the facet element ``facet``
    ("point": weight 1; "line2"/"line3": |dx/dξ| Gauss weights, exact to ``degree``, default
    2·order + 1)."""
    el = ELEMENTS[facet]
    if el.reference == "point":
        return np.ones((1, 1)), np.ones((coords.shape[0], 1)), coords.copy()
    pts, w = el.quadrature(2 * el.order + 1 if degree is None else degree)
    n, dn = el.shape(pts), el.dshape(pts)[..., 0]
    tangent = np.einsum("fai,qa->fqi", coords, dn)
    return n, w[None, :] * np.linalg.norm(tangent, axis=-1), np.einsum("qa,fai->fqi", n, coords)


def congruent_cells(coords: np.ndarray) -> np.ndarray:
    """``coords`` (n_el, nen, dim), or its first cell alone (1, nen, dim) when every cell is a
    translate of it (uniform structured meshes): its element matrices then serve all."""
    rel = coords - coords[:, :1]
    size = np.abs(rel[0]).max()
    return coords[:1] if np.abs(rel - rel[:1]).max() <= 1e-12 * size else coords
