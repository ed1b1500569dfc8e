"""Errors against exact fields, and measured convergence rates."""
from __future__ import annotations

from typing import Callable

import numpy as np

from ..fem.geometry import geometry, rule_degree


def _coordinates(points: np.ndarray) -> np.ndarray:
    """What exact fields receive: x (n,) in 1D, points (n, dim) otherwise."""
    return points[:, 0] if points.shape[1] == 1 else points


def l2_error(problem, values: np.ndarray, exact: Callable) -> float:
    """‖v_h − v‖_L2 over the mesh for a nodal field ``values`` (n_nodes,) or (n_nodes, k);
    ``exact`` maps coordinates (x (n,) in 1D, (n, dim) otherwise) to (n,) or (n, k).
    Gauss quadrature exact to degree 2p + 2 (units of v times m^(dim/2); in axisymmetry
    over the body of revolution, m^(3/2))."""
    mesh, el = problem.mesh, problem.element
    geo = geometry(el, mesh.nodes[mesh.cells], rule_degree(el, "errors"),
                   axisymmetric=problem.case.axisymmetric)
    vh = np.einsum("qa,ea...->eq...", geo.N, np.asarray(values)[mesh.cells])
    v = np.asarray(exact(_coordinates(geo.points.reshape(-1, mesh.dim)))).reshape(vh.shape)
    diff = (vh - v).reshape(*geo.wdet.shape, -1)
    return float(np.sqrt(np.sum(geo.wdet[..., None] * diff**2)))


def l2_norm(problem, exact: Callable) -> float:
    """‖v‖_L2 of a function over the mesh's domain (the quadrature of :func:`l2_error`)."""
    probe = np.asarray(exact(_coordinates(problem.mesh.nodes)))
    return l2_error(problem, np.zeros_like(probe, dtype=float), exact)


def fit_rate(sizes, errors) -> float:
    """Slope of log(error) against log(size) by least squares (the measured order).

    >>> round(fit_rate([1.0, 0.5, 0.25], [4.0, 1.0, 0.25]), 12)
    2.0
    """
    return float(np.polyfit(np.log(sizes), np.log(errors), 1)[0])
