"""Ready-made problems: the 1D layer of the exact series (``hydrolab.verify.analytic``)."""
from __future__ import annotations

from ..fem.elements import get
from ..mesh import line
from ..model import Material
from .conditions import Dirichlet, Flux, Traction
from .problem import InitialC, Problem
from .timefunctions import constant


def layer(material: Material | None = None, length: float = 1e-3, n_el: int = 16,
          element: str = "line2", c_b=None, traction=None, flux_right=None,
          initial_c: InitialC = 0.0) -> Problem:
    """The 1D layer in uniaxial strain: u = 0 and no flux at x = 0; at x = L a total
    traction (default 0), and either a concentration ``c_b`` or an outward flux (default
    none).  ``c_b``, ``traction`` and ``flux_right`` are numbers or time functions (SI).

    >>> p = layer(c_b=10.0, n_el=4)
    >>> p.mesh.n_nodes, p.element.name, p.case.name
    (5, 'line2', 'uniaxial')
    """
    el = get(element, dim=1)
    mesh = line(length, n_el, order=el.order)
    dirichlet = [Dirichlet("u", "left", constant(0.0))]
    if c_b is not None:
        dirichlet.append(Dirichlet("c", "right", c_b))
    tractions = (Traction("right", 0.0 if traction is None else traction),)
    fluxes = () if flux_right is None else (Flux("right", flux_right),)
    return Problem(mesh, el, material or Material(), tuple(dirichlet), tractions, fluxes, initial_c)
