"""Post-processing of 2D results: strains, total stress, ion flux, ion content, reactions,
L2 errors.  Values at points are interpolated with the element's shape functions."""
from __future__ import annotations

from typing import Callable

import numpy as np

from .elements import plane_matrices as pm
from .plate import PlateProblem, PlateSystem, congruent_cells
from .probes import locate


def _gradients_at(problem: PlateProblem, points):
    """Cells (n_p,), shape functions (n_p, nen) and gradients (n_p, nen, 2) at points."""
    mesh, el = problem.mesh, problem.element
    cells, ref = locate(mesh, el, points)
    n = el.shape(ref[:, 0], ref[:, 1])
    dn = el.dshape(ref[:, 0], ref[:, 1])
    coords = mesh.nodes[mesh.cells[cells]]
    jac = np.einsum("pai,pak->pik", coords, dn)
    grad = np.einsum("pak,pki->pai", dn, np.linalg.inv(jac))
    return cells, n, grad


def strain(problem: PlateProblem, u: np.ndarray, points) -> np.ndarray:
    """In-plane strains (ε_xx, ε_yy, 2ε_xy) at points: (n_p, 3); u is (n_nodes, 2)."""
    cells, _, g = _gradients_at(problem, points)
    ue = u[problem.mesh.cells[cells]]                          # (n_p, nen, 2)
    du = np.einsum("pai,paj->pij", ue, g)                      # du_i/dx_j
    return np.column_stack([du[:, 0, 0], du[:, 1, 1], du[:, 0, 1] + du[:, 1, 0]])


def stress(problem: PlateProblem, u: np.ndarray, c: np.ndarray, points) -> np.ndarray:
    """Total in-plane stress (σ_xx, σ_yy, σ_xy) = C ε + χ RT β c (1, 1, 0) at points, Pa."""
    c_voigt, beta, _ = problem.constitutive()
    m = problem.material
    cells, n, _ = _gradients_at(problem, points)
    c_p = np.einsum("pa,pa->p", n, c[problem.mesh.cells[cells]])
    return strain(problem, u, points) @ c_voigt.T + m.chi * m.RT * beta * c_p[:, None] * [1, 1, 0]


def ion_flux(problem: PlateProblem, c: np.ndarray, points) -> np.ndarray:
    """J = −D ∇c at points: (n_p, 2) in mol/(m² s)."""
    cells, _, g = _gradients_at(problem, points)
    return -problem.material.D * np.einsum("pa,pai->pi", c[problem.mesh.cells[cells]], g)


def ion_content(problem: PlateProblem, u: np.ndarray, c: np.ndarray) -> float:
    """∫ (c + c0 ε_v) dA per unit thickness (mol/m), ε_v the 3D volume strain (in plane
    stress it includes ε_zz: c + c0 ε_v = S c + c0 β tr ε, see :mod:`hydrolab.plate`)."""
    mesh = problem.mesh
    _, beta, capacity = problem.constitutive()
    # the cells as the assembly sees them (one cell for all on uniform meshes)
    geo = pm.geometry(problem.element, congruent_cells(mesh.nodes[mesh.cells]))
    g = np.broadcast_to(geo.G, (mesh.n_el,) + geo.G.shape[1:])
    w = np.broadcast_to(geo.wdet, (mesh.n_el, geo.wdet.shape[1]))
    c_q = geo.N @ c[mesh.cells].T                               # (nq, n_el)
    tr = np.einsum("eai,eqai->eq", u[mesh.cells], g)            # ∇·u at quadrature points
    return float(np.sum(w * (capacity * c_q.T + problem.material.c0 * beta * tr)))


def reaction(system: PlateSystem, u: np.ndarray, c: np.ndarray, boundary: str, t: float):
    """Total force (R_x, R_y) per unit thickness (N/m) that the supports of ``boundary``
    exert: the residual K_s u + χRTβ M c − F_s of (31) summed over its nodes."""
    f_s, _ = system.loads(t)
    r = system.K_s @ u.ravel() + system.coupling * (system.M @ c) - f_s
    nodes = system.problem.mesh.boundaries[boundary]
    return np.array([r[2 * nodes].sum(), r[2 * nodes + 1].sum()])


def l2_error(problem: PlateProblem, values: np.ndarray,
             exact: Callable[[np.ndarray], np.ndarray]) -> float:
    """‖v_h − v‖_L2 for a nodal field (n_nodes,) or (n_nodes, 2); ``exact`` maps points
    (n, 2) to (n,) or (n, 2).  Quadrature exact to degree 2p + 2."""
    mesh, el = problem.mesh, problem.element
    coords = mesh.nodes[mesh.cells]
    geo = pm.geometry(el, coords, 2 * el.order + 2)
    points = np.einsum("qa,eai->eqi", geo.N, coords)
    vh = np.einsum("qa,ea...->eq...", geo.N, values[mesh.cells])
    v = np.asarray(exact(points.reshape(-1, 2))).reshape(vh.shape)
    diff = (vh - v).reshape(*geo.wdet.shape, -1)
    return float(np.sqrt(np.sum(geo.wdet[..., None] * diff**2)))
