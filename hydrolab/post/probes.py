"""Point location and interpolation with the element's shape functions, in any dimension."""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from ..fem.elements import Element
from ..mesh import Mesh
from ..errors import InputError


def as_points(mesh: Mesh, points) -> np.ndarray:
    """``points`` as an (n_p, dim) array; on a 1D mesh, x values (n_p,) are accepted."""
    p = np.asarray(points, dtype=float)
    if mesh.dim == 1 and p.ndim <= 1:
        return p.reshape(-1, 1)
    return np.atleast_2d(p)


def _inverse_map(element: Element, coords: np.ndarray, points: np.ndarray, n_iter: int = 12):
    """Reference coordinates (..., dim) of ``points`` (..., dim) in cells ``coords``
    (..., nen, dim), by Newton's method on x(ξ) = Σ N_a(ξ) x_a (one step for affine cells)."""
    shape = points.shape
    ref = np.broadcast_to(element.centre(), shape).reshape(-1, shape[-1]).copy()
    coords = coords.reshape(-1, *coords.shape[-2:])
    points = points.reshape(-1, shape[-1])
    for _ in range(n_iter):
        n, dn = element.shape(ref), element.dshape(ref)                  # (m, nen), (m, nen, dim)
        x = np.einsum("ma,mai->mi", n, coords)
        jac = np.einsum("mai,mak->mik", coords, dn)
        ref = ref - np.linalg.solve(jac, (x - points)[..., None])[..., 0]
    return ref.reshape(shape)


def locate(mesh: Mesh, element: Element, points, candidates: int = 8):
    """Cell index (n_p,) and reference coordinates (n_p, dim) of each point (n_p, dim) in m.

    Raises InputError naming the first point that lies outside the mesh.
    """
    points = as_points(mesh, points)
    centroids = mesh.nodes[mesh.cells].mean(axis=1)
    k = min(candidates, mesh.n_el)
    _, near = cKDTree(centroids).query(points, k=k)
    near = near.reshape(points.shape[0], k)
    ref = _inverse_map(element, mesh.nodes[mesh.cells[near]],
                       np.broadcast_to(points[:, None, :], (points.shape[0], k, points.shape[1])))
    inside = element.inside(ref)
    found = inside.any(axis=1)
    if not found.all():
        bad = int(np.argmin(found))
        shown = points[bad].tolist() if mesh.dim > 1 else float(points[bad, 0])
        raise InputError(f"points[{bad}] = {shown!r} is out of range: allowed points inside "
                         "the mesh")
    first = np.argmax(inside, axis=1)
    rows = np.arange(points.shape[0])
    return near[rows, first], ref[rows, first]


def weights(mesh: Mesh, element: Element, points):
    """Located once, used at every step: the cells' node indices (n_p, nen) and the shape
    function values (n_p, nen) at points (n_p, dim) (or x (n_p,) in 1D)."""
    cells, ref = locate(mesh, element, points)
    return mesh.cells[cells], element.shape(ref)


def evaluate(located, values: np.ndarray) -> np.ndarray:
    """Values of a nodal field (n_nodes, ...) at the points ``located`` by :func:`weights`."""
    nodes, n = located
    return np.einsum("pa,pa...->p...", n, np.asarray(values)[nodes])


def interpolate(mesh: Mesh, element: Element, values: np.ndarray, points) -> np.ndarray:
    """Values of a nodal field (n_nodes, ...) at points (n_p, dim) (or x (n_p,) in 1D),
    with the element's shape functions (not the nearest node); returns (n_p, ...)."""
    return evaluate(weights(mesh, element, points), values)
