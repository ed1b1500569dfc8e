"""The statement of a 1D problem (uniaxial strain): mesh, element, material, conditions."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Union

import numpy as np

from . import mesh as meshes
from .boundary import Dirichlet, DirichletDofs, Field, Flux, Piecewise, Traction, check_boundaries, constant
from .elements.line import LineElement, get
from .material import Material
from .mesh import Mesh

InitialC = Union[float, Piecewise, Callable[[np.ndarray], np.ndarray]]


@dataclass(frozen=True)
class Problem:
    """A coupled problem on a 1D mesh (uniaxial strain: ε_v = du/dx).

    Attributes
    ----------
    mesh : the mesh; ``boundaries`` names its node sets.
    element : a :class:`LineElement` of the mesh's order.
    material : the :class:`Material` (its convention sets the coupling sign).
    dirichlet, tractions, fluxes : tuples of boundary conditions.
    initial_c : initial concentration increment (mol/m³): a number, :class:`Piecewise`,
        or a callable of node coordinates (n_nodes,).  The initial displacement is the one in
        equilibrium with it.
    body_force : :class:`Field` of the body force f (N/m³) of Eq. (19), ``fn(points, t)``
        with points (n, 1); or None.
    source : :class:`Field` of an ion source (mol/(m³ s)) added to the right of Eq. (20) (not
        in the paper; used by manufactured solutions); or None.
    """

    mesh: Mesh
    element: LineElement
    material: Material
    dirichlet: tuple = ()
    tractions: tuple = ()
    fluxes: tuple = ()
    initial_c: InitialC = 0.0
    body_force: Field | None = None
    source: Field | None = None

    def __post_init__(self):
        self.material.check_well_posed(self.material.oedometric)
        check_boundaries(self.mesh, self.element, self.dirichlet, (*self.tractions, *self.fluxes),
                         ("u", "c"), self.mesh.boundaries)
        offset = {"u": 0, "c": self.mesh.n_nodes}      # refuse two values on one dof now
        DirichletDofs(self.dirichlet, self.mesh.boundaries, self.mesh.nodes,
                      lambda field, nodes: nodes + offset[field])
        if not any(bc.field == "u" for bc in self.dirichlet):
            raise ValueError("dirichlet: no displacement is prescribed, so u is defined only up "
                             "to a rigid motion; allowed: at least one Dirichlet('u', ...)")

    def initial_concentration(self) -> np.ndarray:
        """Initial c at the nodes, (n_nodes,) in mol/m³ (before Dirichlet values are applied)."""
        x = self.mesh.nodes[:, 0]
        if callable(self.initial_c):
            return np.asarray(self.initial_c(x), dtype=float) * np.ones_like(x)
        return np.full_like(x, float(self.initial_c))


def layer(material: Material | None = None, length: float = 1e-3, n_el: int = 16,
          element: str = "line2", c_b=None, traction=None, flux_right=None,
          initial_c: InitialC = 0.0) -> Problem:
    """The 1D layer of ``hydrolab.analytic``: u = 0 and no flux at x = 0; at x = L a total
    traction (default 0), and either a concentration ``c_b`` or an outward flux (default none).

    ``c_b``, ``traction`` and ``flux_right`` are numbers or time functions (SI).

    >>> p = layer(c_b=10.0, n_el=4)
    >>> p.mesh.n_nodes, p.element.name
    (5, 'line2')
    """
    el = get(element)
    mesh = meshes.line(length, n_el, order=el.order)
    dirichlet = [Dirichlet("u", "left", constant(0.0))]
    if c_b is not None:
        dirichlet.append(Dirichlet("c", "right", c_b))
    tractions = (Traction("right", 0.0 if traction is None else traction),)
    fluxes = () if flux_right is None else (Flux("right", flux_right),)
    return Problem(mesh, el, material or Material(), tuple(dirichlet), tractions, fluxes, initial_c)


__all__ = ["Problem", "layer"]
