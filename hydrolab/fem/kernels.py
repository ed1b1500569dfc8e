"""Element matrices of Eqs. (33)-(34) for all cells at once, in any dimension.

Displacement dofs are interleaved per node (u_x[, u_y]); strains are in Voigt order
((ε_xx) in 1D, (ε_xx, ε_yy, 2ε_xy) in 2D, (ε_rr, ε_zz, 2ε_rz, ε_θθ) in axisymmetry, with
ε_θθ = u_r / r); ``trace`` is the Voigt vector m of the identity, so that ε_v = m·B u.
"""
from __future__ import annotations

import numpy as np

from .contract import contract
from .geometry import Geometry


def diffusion(geo: Geometry) -> np.ndarray:
    """∫ ∇N·∇Nᵀ, (n_el, nen, nen), in m^(dim−2); times D gives K_c (33)."""
    return np.einsum("eq,eqai,eqbi->eab", geo.wdet, geo.G, geo.G)


def mass(geo: Geometry) -> np.ndarray:
    """∫ N Nᵀ, (n_el, nen, nen), in m^dim: the capacity X (34)."""
    return np.einsum("eq,qa,qb->eab", geo.wdet, geo.N, geo.N)


def facet_mass(shape: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """∫_Γ N Nᵀ dS on each facet, (n_f, nfn, nfn) in m^(dim−1): ``shape`` (nq, nfn) at the
    facet's points, ``weights`` (n_f, nq) the rule's weights times the facet measure (see
    :func:`hydrolab.fem.geometry.facet_geometry`); a membrane's form h ∫ N Nᵀ."""
    return np.einsum("fq,qa,qb->fab", weights, shape, shape)


def strain_matrix(geo: Geometry) -> np.ndarray:
    """B_u, (n_el, nq, n_voigt, dim·nen) in 1/m: Voigt strains of interleaved displacements
    (the hoop row N_a / r of an axisymmetric geometry last; r > 0 at Gauss points)."""
    n_el, nq, nen, dim = geo.G.shape
    if dim == 1:
        return geo.G.reshape(n_el, nq, 1, nen)
    b = np.zeros((n_el, nq, 4 if geo.axisymmetric else 3, nen, 2))
    b[:, :, 0, :, 0] = geo.G[..., 0]
    b[:, :, 1, :, 1] = geo.G[..., 1]
    b[:, :, 2, :, 0] = geo.G[..., 1]
    b[:, :, 2, :, 1] = geo.G[..., 0]
    if geo.axisymmetric:
        b[:, :, 3, :, 0] = geo.N[None] / geo.radius[..., None]
    return b.reshape(n_el, nq, b.shape[2], 2 * nen)


def coupling(geo: Geometry, trace) -> np.ndarray:
    """∫ B_vᵀ N, B_v = m·B_u, (n_el, dim·nen, nen) in m^(dim−1): the matrix M of (34)."""
    b_v = np.einsum("i,eqia->eqa", np.asarray(trace, dtype=float), strain_matrix(geo))
    return np.einsum("eq,eqa,qb->eab", geo.wdet, b_v, geo.N)


def elastic(geo: Geometry, c_voigt: np.ndarray) -> np.ndarray:
    """∫ B_uᵀ C B_u, (n_el, dim·nen, dim·nen) in N/m^(3−dim): K_s (33); ``c_voigt`` in Pa."""
    b = strain_matrix(geo)
    return contract("eq,eqia,ij,eqjb->eab", geo.wdet, b, c_voigt, b)


def load(geo: Geometry, values: np.ndarray) -> np.ndarray:
    """∫ N v for a field sampled at the quadrature points, ``values`` (n_el, nq[, k]):
    (n_el, nen[, k])."""
    return np.einsum("eq,qa,eq...->ea...", geo.wdet, geo.N, values)
