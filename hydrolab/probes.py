"""Point location and interpolation at probe points (2D meshes)."""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from .elements.plane import PlaneElement
from .mesh import Mesh


def _inverse_map(element: PlaneElement, coords: np.ndarray, points: np.ndarray, n_iter: int = 12):
    """Reference coordinates (..., 2) of ``points`` (..., 2) in cells ``coords`` (..., nen, 2),
    by Newton's method on x(ξ) = Σ N_a(ξ) x_a (one step for affine cells)."""
    start = (0.0, 0.0) if element.reference == "quad" else (1 / 3, 1 / 3)
    ref = np.broadcast_to(np.asarray(start), points.shape).copy()
    for _ in range(n_iter):
        n = element.shape(ref[..., 0], ref[..., 1])                    # (..., nen)
        dn = element.dshape(ref[..., 0], ref[..., 1])                  # (..., nen, 2)
        x = np.einsum("...a,...ai->...i", n, coords)
        jac = np.einsum("...ai,...ak->...ik", coords, dn)
        ref = ref - np.linalg.solve(jac, (x - points)[..., None])[..., 0]
    return ref


def locate(mesh: Mesh, element: PlaneElement, points, candidates: int = 8):
    """Cell index (n_p,) and reference coordinates (n_p, 2) of each point (n_p, 2) in m.

    Raises ValueError naming the first point that lies outside the mesh.
    """
    points = np.atleast_2d(np.asarray(points, dtype=float))
    centroids = mesh.nodes[mesh.cells].mean(axis=1)
    k = min(candidates, mesh.n_el)
    _, near = cKDTree(centroids).query(points, k=k)
    near = near.reshape(points.shape[0], k)
    ref = _inverse_map(element, mesh.nodes[mesh.cells[near]], points[:, None, :])
    inside = element.inside(ref)
    found = inside.any(axis=1)
    if not found.all():
        bad = int(np.argmin(found))
        raise ValueError(f"points[{bad}] = {points[bad].tolist()} is out of range: allowed "
                         "points inside the mesh")
    first = np.argmax(inside, axis=1)
    rows = np.arange(points.shape[0])
    return near[rows, first], ref[rows, first]


def interpolate(mesh: Mesh, element: PlaneElement, values: np.ndarray, points) -> np.ndarray:
    """Values of a nodal field (n_nodes, ...) at points (n_p, 2), with the element's shape
    functions (not the nearest node); returns (n_p, ...)."""
    cells, ref = locate(mesh, element, points)
    n = element.shape(ref[:, 0], ref[:, 1])                            # (n_p, nen)
    return np.einsum("pa,pa...->p...", n, np.asarray(values)[mesh.cells[cells]])


def interpolate_line(mesh: Mesh, element, values: np.ndarray, points) -> np.ndarray:
    """Values of a nodal field (n_nodes,) of a 1D mesh at points x (n_p,) in m, with the
    element's shape functions; returns (n_p,)."""
    x = np.atleast_1d(np.asarray(points, dtype=float)).ravel()
    xn = mesh.nodes[:, 0]
    xa, xb = xn[mesh.cells[:, 0]], xn[mesh.cells[:, 1]]
    cell = np.clip(np.searchsorted(xb, x, side="left"), 0, mesh.n_el - 1)
    if np.any((x < xa.min() - 1e-12) | (x > xb.max() + 1e-12)):
        bad = int(np.argmax((x < xa.min()) | (x > xb.max())))
        raise ValueError(f"points[{bad}] = {x[bad]!r} is out of range: allowed points in the mesh")
    xi = 2 * (x - xa[cell]) / (xb[cell] - xa[cell]) - 1
    return np.einsum("pa,pa->p", element.shape(xi), values[mesh.cells[cell]])
