"""What an axisymmetric problem needs of its mesh and conditions: the body of revolution
lies at r = x ≥ 0, the axis r = 0 carries u_r = 0 (the hoop strain u_r / r stays finite),
and only the linear model is offered there.

The element integrals never divide by zero: Gauss points lie inside the cells, so r > 0
wherever the hoop strain N_a / r is evaluated.  u_r = 0 on the axis is what finite energy
demands (∫ (u_r / r)² r dr diverges otherwise), but the quadrature would not see it, so it is
asked for explicitly rather than assumed.
"""
from __future__ import annotations

import numpy as np

from .timefunctions import bounds
from ..errors import InputError


def check_axis(problem) -> None:
    """Refuse, for plane = "axisymmetric": nodes at r < 0; nodes on the axis r = 0 whose
    u_r ("ux") no condition holds at zero."""
    if not problem.case.axisymmetric:
        return
    nodes = problem.mesh.nodes
    size = np.ptp(nodes, axis=0).max()
    r = nodes[:, 0]
    if r.min() < -1e-12 * size:
        k = int(np.argmin(r))
        raise InputError(f"plane = 'axisymmetric': node {k} lies at r = x = {r[k]:.6g} m; "
                         "allowed: the body of revolution at r >= 0 (x is the radius)")
    on_axis = np.flatnonzero(r <= 1e-12 * size)
    held = [problem.mesh.boundaries[d.boundary] for d in problem.all_dirichlet
            if d.field == "ux" and bounds(d.value) == (0.0, 0.0)]
    loose = np.setdiff1d(on_axis, np.concatenate(held) if held else [])
    if loose.size:
        raise InputError(f"plane = 'axisymmetric': {loose.size} node(s) on the axis r = 0 (first: "
                         f"node {loose[0]}) have u_r free; allowed: u_r = 0 on the axis, e.g. "
                         "Dirichlet('ux', 'left', 0.0) on a mesh whose left side is the axis")
