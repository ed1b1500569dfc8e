"""Fields at points: strains, total stress and ion flux from nodal u and c."""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..model import generated_content as law
from .probes import locate


def _gradients_at(problem, points):
    """Cells (n_p,), shape functions (n_p, nen) and gradients (n_p, nen, dim) at points."""
    mesh, el = problem.mesh, problem.element
    cells, ref = locate(mesh, el, points)
    n, dn = el.shape(ref), el.dshape(ref)
    jac = np.einsum("pai,pak->pik", mesh.nodes[mesh.cells[cells]], dn)
    return cells, n, np.einsum("pak,pki->pai", dn, np.linalg.inv(jac))


def strain(problem, u: np.ndarray, points) -> np.ndarray:
    """Voigt strains at points: (n_p, 1) (ε_xx) in 1D, (n_p, 3) (ε_xx, ε_yy, 2ε_xy) in 2D,
    (n_p, 4) (ε_rr, ε_zz, 2ε_rz, ε_θθ) on a body of revolution, the hoop strain u_r/r (on the
    axis its limit ∂u_r/∂r, u_r being 0 there); u is (n_nodes,) in 1D or (n_nodes, 2)."""
    cells, n, g = _gradients_at(problem, points)
    ue = np.asarray(u).reshape(problem.mesh.n_nodes, -1)[problem.mesh.cells[cells]]
    du = np.einsum("pai,paj->pij", ue, g)                      # du_i/dx_j
    if problem.mesh.dim == 1:
        return du[:, 0, :1]
    plane = [du[:, 0, 0], du[:, 1, 1], du[:, 0, 1] + du[:, 1, 0]]
    if not problem.case.axisymmetric:
        return np.column_stack(plane)
    r = np.asarray(points, dtype=float).reshape(-1, 2)[:, 0]
    u_r = np.einsum("pa,pa->p", n, ue[..., 0])
    on_axis = r <= 1e-12 * np.abs(problem.mesh.nodes[:, 0]).max()
    hoop = np.where(on_axis, du[:, 0, 0], u_r / np.where(on_axis, 1.0, r))
    return np.column_stack(plane + [hoop])


def stress(problem, u: np.ndarray, c: np.ndarray, points) -> np.ndarray:
    """Total stress σ = C ε + χ RT β c m at points (Voigt, Pa, in :func:`strain`'s order):
    (n_p, 1), (n_p, 3), or (n_p, 4) with the hoop stress σ_θθ last on a body of revolution."""
    c_voigt, beta, _ = problem.case.factors(problem.material)
    m = problem.material
    cells, n, _ = _gradients_at(problem, points)
    c_p = np.einsum("pa,pa->p", n, c[problem.mesh.cells[cells]])
    chem = m.chi * m.RT * beta * c_p[:, None] * np.asarray(problem.case.trace)
    eps = strain(problem, u, points)
    if problem.model == "finite-strain":            # rung 2: the neo-Hookean P_el (1st Piola)
        return eps @ c_voigt.T + law.stress_excess(eps, m.lam, m.mu) + chem
    return eps @ c_voigt.T + chem


def ion_flux(problem, c: np.ndarray, points, u: np.ndarray | None = None) -> np.ndarray:
    """J = −D ∇c at points: (n_p, dim) in mol/(m² s).  For model = "finite-strain" (1D) the
    flux per reference area, −D (∂c/∂X) / λ with λ = 1 + ∂u/∂X, which needs ``u``."""
    cells, _, g = _gradients_at(problem, points)
    flux = -problem.material.D * np.einsum("pa,pai->pi", c[problem.mesh.cells[cells]], g)
    if problem.model != "finite-strain":
        return flux
    if u is None:
        raise InputError("ion_flux: u = None is out of range for model = 'finite-strain': "
                         "allowed the displacement (the flux per reference area divides by "
                         "the stretch 1 + ∂u/∂X)")
    return flux / (1 + strain(problem, u, points))
