"""Meshes moved by a map of their nodes (checked cell by cell), the standard distortion of a
rectangle, and nodes found by position.

``moved(mesh, fn)`` is the documented way to change node coordinates: unlike
``dataclasses.replace(mesh, nodes=...)`` it refuses a map that inverts or flattens a cell.
"""
from __future__ import annotations

from dataclasses import replace
from typing import Callable

import numpy as np

from ..fem.elements import CELLS, ELEMENTS, get
from ..fem.geometry import determinants
from .mesh import Mesh
from ..errors import InputError

#: the largest allowed ``amplitude`` of :func:`distorted` (excluded), per element: its
#: ``distortion``, 1/(2π c) with c the bound of the element's interpolant,
#: |∂₁f_h + ∂₂f_h| <= c·max|∇f|; every cell then keeps det J >= (1 − amplitude/limit)·det J₀
DISTORTION_LIMITS = {name: ELEMENTS[name].distortion for name in CELLS[2]}
#: the default tolerance of :func:`nodes_at`, relative to the smallest node spacing of a cell
REL_TOL = 1e-6


def moved(mesh: Mesh, fn: Callable[[np.ndarray], np.ndarray]) -> Mesh:
    """A copy of ``mesh`` whose nodes are ``fn(nodes)``; the same cells, sets and regions.

    Parameters
    ----------
    mesh : the mesh; its ``element`` names the cells' element.
    fn : maps node coordinates (n_nodes, dim) in m to new ones (n_nodes, dim) in m; it gets a
        copy, so it may work in place.

    Returns
    -------
    Mesh : ``dataclasses.replace(mesh, nodes=fn(nodes))`` once every cell is checked.

    Raises
    ------
    InputError
        The output is not finite or not (n_nodes, dim) (the shape is named), or a cell is
        inverted or degenerate (det J <= 0, or below 1e-12 of its size^dim, at one of its
        nodes or quadrature points): the first such cell is named.

    >>> from hydrolab.mesh import rectangle
    >>> m = moved(rectangle(2.0, 1.0, 2, 1), lambda p: 2.0 * p)
    >>> m.nodes[-1].tolist(), m.cells.tolist() == rectangle(2.0, 1.0, 2, 1).cells.tolist()
    ([4.0, 2.0], True)
    >>> moved(m, lambda p: p * [-1.0, 1.0])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    hydrolab.errors.InputError: fn = <lambda> is out of range: cell 0 is inverted (Jacobian determinant -1 ...
    """
    el = get(mesh.element)
    new = np.asarray(fn(mesh.nodes.copy()), dtype=float)
    name = getattr(fn, "__name__", type(fn).__name__)
    if new.shape != mesh.nodes.shape:
        raise InputError(f"fn = {name} is out of range: it returned shape {new.shape}; allowed "
                         f"(n_nodes, dim) = {mesh.nodes.shape}")
    finite = np.all(np.isfinite(new), axis=1)
    if not finite.all():
        bad = int(np.argmin(finite))
        raise InputError(f"fn = {name} is out of range: node {bad} is moved to "
                         f"{new[bad].tolist()}; allowed finite coordinates")
    _check_orientation(new, mesh.cells, el, name)
    return replace(mesh, nodes=new)


def _check_orientation(nodes, cells, el, name) -> None:
    """InputError naming the first cell whose det J is not clearly positive at a node or a
    quadrature point (:func:`~hydrolab.fem.geometry.determinants`)."""
    pts = np.vstack([np.asarray(el.nodes, dtype=float), el.quadrature()[0]])
    det, flat = determinants(el, nodes[cells], pts)
    if flat.any():
        bad = int(np.argmax(flat.any(axis=1)))
        q = int(np.argmin(det[bad]))
        where = f"local node {q}" if q < el.nen else f"quadrature point {q - el.nen}"
        kind = "inverted" if det[bad, q] < 0 else "degenerate"
        raise InputError(f"fn = {name} is out of range: cell {bad} is {kind} (Jacobian "
                         f"determinant {det[bad, q]:.3g} at its {where}, nodes "
                         f"{cells[bad].tolist()}); allowed maps that keep every cell "
                         f"counter-clockwise ({el.name}: nodes counter-clockwise) with "
                         "positive area")


def distorted(mesh: Mesh, amplitude: float) -> Mesh:
    """A rectangle's mesh moved by the smooth map x_k += amplitude·L_k·sin(2πs₁)·sin(2πs₂),
    k = 1, 2, with s = (x − x_min)/L the position in the bounding box of sides L (m).

    The displacement vanishes on the bounding box, so every boundary node (and facet) of a
    rectangle stays where it was and its edges stay straight; all nodes, midside and centre
    nodes included, follow the map, so interior edges of quadratic cells curve
    isoparametrically.  This is what makes a problem that is 1D in x on a structured
    rectangle exercise the 2D assembly: cells are no longer congruent nor affine, the
    y-couplings no longer cancel cell by cell, while the domain, its sides and the exact
    solution are unchanged.

    Parameters
    ----------
    mesh : a 2D mesh, meant for :func:`~hydrolab.mesh.rectangle` meshes.
    amplitude : the largest displacement in units of the bounding box;
        0 <= amplitude < ``DISTORTION_LIMITS[element]`` (the element's ``distortion``:
        1/(4π) ≈ 0.080 for linear cells, 1/(10π) ≈ 0.032 for quadratic quadrilaterals,
        1/(12π) ≈ 0.027 for the quadratic triangle). In that range no cell of a
        ``rectangle`` mesh (any nx, ny, grading) inverts: det J / det J₀ =
        1 + amplitude·(∂₁ + ∂₂)f_h with f_h the element's interpolant of
        f = sin(2πs₁)sin(2πs₂). Other meshes are checked by :func:`moved`.

    >>> from hydrolab.mesh import rectangle
    >>> m = distorted(rectangle(2.0, 1.0, 4, 4), 0.05)
    >>> m.nodes[6].round(3).tolist(), bool(np.all(m.nodes[m.boundaries["top"], 1] == 1.0))
    ([0.6, 0.3], True)
    """
    el = get(mesh.element, dim=2)
    limit = DISTORTION_LIMITS[el.name]
    if not (isinstance(amplitude, (int, float, np.floating)) and 0 <= amplitude < limit):
        raise InputError(f"amplitude = {amplitude!r} is out of range: allowed 0 <= amplitude "
                         f"< {limit:.4g} ({el.name}, in units of the bounding box)")
    low, size = mesh.nodes.min(axis=0), np.ptp(mesh.nodes, axis=0)

    def sine_distortion(p):
        s = (p - low) / size
        bump = np.sin(2 * np.pi * s[:, 0]) * np.sin(2 * np.pi * s[:, 1])
        bump[(s <= 0).any(axis=1) | (s >= 1).any(axis=1)] = 0.0     # exactly on the sides
        return p + amplitude * bump[:, None] * size

    return moved(mesh, sine_distortion)


def _point(mesh: Mesh, point) -> np.ndarray:
    p = np.atleast_1d(np.asarray(point, dtype=float))
    if p.shape != (mesh.dim,) or not np.all(np.isfinite(p)):
        raise InputError(f"point = {point!r} is out of range: allowed {mesh.dim} finite "
                         "coordinate(s) in m" + (" (a float or shape (1,))" if mesh.dim == 1
                                                 else f" (shape ({mesh.dim},))"))
    return p


def nearest_node(mesh: Mesh, point) -> int:
    """The index of the node nearest to ``point`` (m; a float or (1,) in 1D, (2,) in 2D).

    >>> from hydrolab.mesh import line, rectangle
    >>> nearest_node(rectangle(2.0, 1.0, 2, 1), (0.9, 0.2)), nearest_node(line(1.0, 4), 0.3)
    (1, 1)
    """
    p = _point(mesh, point)
    return int(np.argmin(np.linalg.norm(mesh.nodes - p, axis=1)))


def nodes_at(mesh: Mesh, point, tol: float | None = None) -> int:
    """The index of the node at ``point`` (m; a float or (1,) in 1D, (2,) in 2D), within
    ``tol`` (m); by default ``REL_TOL`` times the smallest distance between the first node of
    a cell and its other nodes.

    Raises InputError naming the point and the nearest node's distance if none is within tol.

    >>> from hydrolab.mesh import line, rectangle
    >>> m = rectangle(2.0, 1.0, 2, 1)
    >>> nodes_at(m, (1.0, 1.0)), nodes_at(m, [2.0, 1e-9], tol=1e-6), nodes_at(line(1.0, 4), 0.75)
    (4, 2, 3)
    >>> nodes_at(m, (0.9, 0.2))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    hydrolab.errors.InputError: point = [0.9, 0.2] is out of range: ... node 1 at [1.0, 0.0], is 0.224 m away
    """
    p = _point(mesh, point)
    if tol is None:
        coords = mesh.nodes[mesh.cells]
        tol = REL_TOL * np.linalg.norm(coords[:, 1:] - coords[:, :1], axis=-1).min()
    elif not (np.isfinite(tol) and tol >= 0):
        raise InputError(f"tol = {tol!r} is out of range: allowed a finite number >= 0 (m)")
    near = nearest_node(mesh, p)
    dist = float(np.linalg.norm(mesh.nodes[near] - p))
    if dist > tol:
        raise InputError(f"point = {p.tolist()} is out of range: allowed within tol = "
                         f"{tol:.3g} m of a node; the nearest, node {near} at "
                         f"{mesh.nodes[near].tolist()}, is {dist:.3g} m away")
    return near
