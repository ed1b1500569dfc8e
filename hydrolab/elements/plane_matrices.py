"""Element matrices of Eqs. (33)-(34) on 2D meshes, for all elements at once.

Isoparametric map x(ξ) = Σ_a N_a(ξ) x_a with Gauss quadrature; the shape functions come from
the sympy derivation (``_generated_plane.py``).  Displacement dofs are interleaved per node
(u_x, u_y); strains in Voigt order (ε_xx, ε_yy, 2ε_xy).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .plane import PlaneElement


@dataclass(frozen=True)
class Geometry:
    """Shape functions N (nq, nen), gradients G (n_el, nq, nen, 2) in 1/m, and quadrature
    weights times det J, wdet (n_el, nq) in m²."""

    N: np.ndarray
    G: np.ndarray
    wdet: np.ndarray


def geometry(element: PlaneElement, coords: np.ndarray, degree: int | None = None) -> Geometry:
    """Map the reference element onto each cell; ``coords`` is (n_el, nen, 2) in m."""
    pts, w = element.quadrature(degree)
    n = element.shape(pts[:, 0], pts[:, 1])
    dn = element.dshape(pts[:, 0], pts[:, 1])                  # (nq, nen, 2)
    jac = np.einsum("eai,qak->eqik", coords, dn)               # dx_i/dξ_k
    det = jac[..., 0, 0] * jac[..., 1, 1] - jac[..., 0, 1] * jac[..., 1, 0]
    if np.any(det <= 0):
        bad = int(np.argmax(np.any(det <= 0, axis=1)))
        raise ValueError(f"cell {bad}: Jacobian determinant <= 0 (inverted or degenerate "
                         "cell); allowed: counter-clockwise, non-degenerate cells")
    inv = np.linalg.inv(jac)                                   # dξ_k/dx_i
    grad = np.einsum("qak,eqki->eqai", dn, inv)
    return Geometry(n, grad, w[None, :] * det)


def diffusion(geo: Geometry) -> np.ndarray:
    """∫ ∇N·∇Nᵀ dA, (n_el, nen, nen), dimensionless; times D gives K_c (33)."""
    return np.einsum("eq,eqai,eqbi->eab", geo.wdet, geo.G, geo.G)


def mass(geo: Geometry) -> np.ndarray:
    """∫ N Nᵀ dA, (n_el, nen, nen) in m²: the capacity X (34)."""
    return np.einsum("eq,qa,qb->eab", geo.wdet, geo.N, geo.N)


def coupling(geo: Geometry) -> np.ndarray:
    """∫ B_vᵀ N_c dA, (n_el, 2 nen, nen) in m: the mass-transport matrix M (34)."""
    m = np.einsum("eq,eqai,qb->eaib", geo.wdet, geo.G, geo.N)
    return m.reshape(m.shape[0], -1, m.shape[-1])


def strain_matrix(geo: Geometry) -> np.ndarray:
    """B_u, (n_el, nq, 3, 2 nen) in 1/m: Voigt strains from interleaved nodal displacements."""
    n_el, nq, nen, _ = geo.G.shape
    b = np.zeros((n_el, nq, 3, nen, 2))
    b[:, :, 0, :, 0] = geo.G[..., 0]
    b[:, :, 1, :, 1] = geo.G[..., 1]
    b[:, :, 2, :, 0] = geo.G[..., 1]
    b[:, :, 2, :, 1] = geo.G[..., 0]
    return b.reshape(n_el, nq, 3, 2 * nen)


def elastic(geo: Geometry, c_voigt: np.ndarray) -> np.ndarray:
    """∫ B_uᵀ C B_u dA, (n_el, 2 nen, 2 nen) in N/m: K_s (33); ``c_voigt`` (3, 3) in Pa."""
    b = strain_matrix(geo)
    return np.einsum("eq,eqia,ij,eqjb->eab", geo.wdet, b, c_voigt, b, optimize=True)


def edge_geometry(edge_element, coords: np.ndarray, degree: int | None = None):
    """Shape functions (nq, nfn) and weights·|dx/dξ| (n_f, nq) in m on edges (n_f, nfn, 2)."""
    from ..quadrature import gauss_line
    xi, w = gauss_line((2 * edge_element.order if degree is None else degree) // 2 + 1)
    n = edge_element.shape(xi)
    dn = edge_element.dshape(xi)
    tangent = np.einsum("fai,qa->fqi", coords, dn)
    return n, w[None, :] * np.linalg.norm(tangent, axis=-1)
