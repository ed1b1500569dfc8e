"""Initial concentrations given by geometry, not by cells: a field of the coordinates projected
onto the finite-element space so that its integral, what a closed body conserves, does not
depend on the mesh.

A region of whole cells snaps to the mesh: a strip 0.275 mm wide on cells 0.55 mm wide is
either one cell or none.  Projecting the strip's indicator instead gives every mesh the same
∫c (up to the composite rule's error, which vanishes as the rule's sub-cells shrink), so a
scene's results converge under refinement.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
import scipy.sparse.linalg as spla

from ..fem import kernels
from ..fem.assembly import assemble
from ..fem.elements import Element
from ..fem.geometry import geometry
from ..fem.quadrature import subdivided
from ..mesh import Mesh
from ..errors import InputError


@dataclass(frozen=True)
class Boxes:
    """c = values[k] (mol/m³) inside boxes[k], 0 outside every box; where boxes overlap the
    later one wins.  A box is (x0, x1) in 1D, (x0, x1, y0, y1) in 2D, in m, edges included.

    >>> Boxes(boxes=((0.0, 1.0, 0.0, 2.0),), values=(5.0,))(np.array([[0.5, 1.0], [1.5, 1.0]])).tolist()
    [5.0, 0.0]
    """

    boxes: tuple
    values: tuple

    def __post_init__(self):
        if len(self.boxes) != len(self.values) or not self.boxes:
            raise InputError(f"boxes: {len(self.boxes)} box(es) for {len(self.values)} value(s); "
                             "allowed: one value per box, at least one box")
        for k, box in enumerate(self.boxes):
            b = np.asarray(box, dtype=float)
            if b.size not in (2, 4) or np.any(b[1::2] <= b[0::2]):
                raise InputError(f"boxes[{k}] = {tuple(box)} is out of range: allowed (x0, x1) or "
                                 "(x0, x1, y0, y1) with x0 < x1, y0 < y1")

    def __call__(self, xy: np.ndarray) -> np.ndarray:
        """Values at points ``xy`` (n,) in 1D or (n, dim), in mol/m³, (n,)."""
        xy = np.asarray(xy, dtype=float)
        xy = xy[:, None] if xy.ndim == 1 else xy
        out = np.zeros(xy.shape[0])
        for box, value in zip(self.boxes, self.values):
            b = np.asarray(box, dtype=float).reshape(-1, 2)
            if b.shape[0] != xy.shape[1]:
                raise InputError(f"boxes: a box of dimension {b.shape[0]} for points of "
                                 f"dimension {xy.shape[1]}; allowed the mesh's dimension")
            inside = np.all((xy >= b[:, 0]) & (xy <= b[:, 1]), axis=1)
            out[inside] = value
        return out


@dataclass(frozen=True)
class Projected:
    """An initial concentration ``fn`` of the coordinates (x (n,) in 1D, (n, 2) in 2D ->
    (n,) mol/m³; jumps allowed), whose nodal values are its L² projection (:func:`project`)
    integrated with the element's rule on ``subdivisions``^dim sub-cells of every cell."""

    fn: Callable[[np.ndarray], np.ndarray]
    subdivisions: int = 8


def project(fn, element: Element, mesh: Mesh, subdivisions: int = 8,
            axisymmetric: bool = False) -> np.ndarray:
    """Nodal values c (n_nodes,) of the projection of ``fn``: lumped, c_i = ∫φ_i f / ∫φ_i,
    where the element admits row-sum lumping (the values then stay within the range of f:
    no overshoot at a jump), else consistent, M c = ∫φ f.  Both keep ∫c_h = ∫f, because the
    shape functions sum to one, so ∫c_h = Σ_i c_i ∫φ_i = Σ_i ∫φ_i f.

    The integrals use the element's mass rule on each of ``subdivisions``^dim congruent
    sub-cells: exact for f smooth on every sub-cell, else in error by O(1/subdivisions)
    of the measure of the cells that a jump of f crosses.  ``axisymmetric``: the integrals
    are over the body of revolution (weights 2πr), so ∫c is the amount in the body.
    """
    rule = subdivided(element.reference, *element.quadrature(), subdivisions)
    geo = geometry(element, mesh.nodes[mesh.cells], rule=rule, gradients=False,
                   axisymmetric=axisymmetric)
    shape, wdet = geo.N, geo.wdet
    f = np.asarray(fn(geo.points[..., 0].ravel() if mesh.dim == 1 else
                      geo.points.reshape(-1, 2)), dtype=float)
    f = (f * np.ones(wdet.size)).reshape(wdet.shape)
    rhs = np.zeros(mesh.n_nodes)
    np.add.at(rhs, mesh.cells, (f * wdet) @ shape)
    if element.lumping:
        size = np.zeros(mesh.n_nodes)
        np.add.at(size, mesh.cells, wdet @ shape)
        return rhs / size
    mass = assemble(mesh.cells, kernels.mass(geometry(element, mesh.nodes[mesh.cells],
                                                      axisymmetric=axisymmetric)), mesh.n_nodes)
    return spla.spsolve(mass.tocsc(), rhs)

