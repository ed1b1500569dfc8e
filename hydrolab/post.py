"""Post-processing of 1D results: field values at quadrature points, norms, conserved quantities."""
from __future__ import annotations

from typing import Callable

import numpy as np

from .elements.line import LineElement
from .mesh import Mesh
from .quadrature import gauss_line
from .system import System


def _at_points(mesh: Mesh, element: LineElement, values: np.ndarray, n_points: int):
    """x, field, d(field)/dx and quadrature weights·Jacobian, each (n_el, n_points)."""
    xi, w = gauss_line(n_points)
    x_nodes = mesh.nodes[:, 0]
    xa, xb = x_nodes[mesh.cells[:, 0]], x_nodes[mesh.cells[:, 1]]
    h = xb - xa
    x = xa[:, None] + (1 + xi[None, :]) * h[:, None] / 2
    local = values[mesh.cells]                                  # (n_el, nen)
    field = local @ element.shape(xi).T
    grad = (local @ element.dshape(xi).T) * (2 / h)[:, None]
    return x, field, grad, w[None, :] * h[:, None] / 2


def l2_error(mesh: Mesh, element: LineElement, values: np.ndarray,
             exact: Callable[[np.ndarray], np.ndarray]) -> float:
    """‖v_h − v‖_L2 over the mesh (units of v · m^½), by Gauss quadrature of order p + 3.

    ``values`` (n_nodes,) are nodal values; ``exact`` maps x (any shape) to v(x).
    """
    x, field, _, wj = _at_points(mesh, element, values, element.order + 3)
    return float(np.sqrt(np.sum(wj * (field - exact(x)) ** 2)))


def l2_norm(mesh: Mesh, element: LineElement, exact: Callable[[np.ndarray], np.ndarray]) -> float:
    """‖v‖_L2 of a function on the mesh's domain (same quadrature as :func:`l2_error`)."""
    return l2_error(mesh, element, np.zeros(mesh.n_nodes), exact)


def ion_content(mesh: Mesh, element: LineElement, u: np.ndarray, c: np.ndarray, c0: float) -> float:
    """∫ (c + c0 ε_v) dx (mol/m²): the conserved quantity of Eq. (20), by quadrature."""
    _, c_q, _, wj = _at_points(mesh, element, c, element.order + 1)
    _, _, eps_q, _ = _at_points(mesh, element, u, element.order + 1)
    return float(np.sum(wj * (c_q + c0 * eps_q)))


def energy(system: System, u: np.ndarray, c: np.ndarray) -> float:
    """½ uᵀK_s u + ½ (RT/c0) cᵀX c: the energy that the "swelling" convention dissipates
    (J/m² in 1D, J/m per unit thickness in 2D); u is (n_nodes,) or (n_nodes, 2)."""
    mat = system.problem.material
    u = np.ravel(u)
    return 0.5 * float(u @ (system.K_s @ u)) + 0.5 * mat.RT / mat.c0 * float(c @ (system.X @ c))


def fit_rate(sizes, errors) -> float:
    """Slope of log(error) against log(size) by least squares (the measured order).

    >>> round(fit_rate([1.0, 0.5, 0.25], [4.0, 1.0, 0.25]), 12)
    2.0
    """
    return float(np.polyfit(np.log(sizes), np.log(errors), 1)[0])
