"""Fields at points: strains, total stress and ion flux from nodal u and c."""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..model import generated_content as law
from ..model import generated_finite as finite_law
from .probes import locate


def _gradients_at(problem, points):
    """Cells (n_p,), shape functions (n_p, nen) and gradients (n_p, nen, dim) at points."""
    mesh, el = problem.mesh, problem.element
    cells, ref = locate(mesh, el, points)
    n, dn = el.shape(ref), el.dshape(ref)
    jac = np.einsum("pai,pak->pik", mesh.nodes[mesh.cells[cells]], dn)
    return cells, n, np.einsum("pak,pki->pai", dn, np.linalg.inv(jac))


def _displacement_gradient(problem, u, points, at=None):
    """du_i/dX_j (n_p, dim, dim) at points and, on a body of revolution, the hoop strain
    u_r/r (n_p,) (on the axis its limit ∂u_r/∂r; None off a body of revolution); ``at``:
    the points' cells, shape functions and gradients if already located."""
    cells, n, g = _gradients_at(problem, points) if at is None else at
    ue = np.asarray(u).reshape(problem.mesh.n_nodes, -1)[problem.mesh.cells[cells]]
    du = np.einsum("pai,paj->pij", ue, g)
    if problem.mesh.dim == 1 or not problem.case.axisymmetric:
        return du, None
    r = np.asarray(points, dtype=float).reshape(-1, 2)[:, 0]
    u_r = np.einsum("pa,pa->p", n, ue[..., 0])
    on_axis = r <= 1e-12 * np.abs(problem.mesh.nodes[:, 0]).max()
    return du, np.where(on_axis, du[:, 0, 0], u_r / np.where(on_axis, 1.0, r))


def strain(problem, u: np.ndarray, points) -> np.ndarray:
    """Voigt strains at points: (n_p, 1) (ε_xx) in 1D, (n_p, 3) (ε_xx, ε_yy, 2ε_xy) in 2D,
    (n_p, 4) (ε_rr, ε_zz, 2ε_rz, ε_θθ) on a body of revolution, the hoop strain u_r/r (on the
    axis its limit ∂u_r/∂r, u_r being 0 there); u is (n_nodes,) in 1D or (n_nodes, 2).  At
    finite strain these are the symmetric part of the displacement gradient ∂u/∂X (stretches
    minus one along principal axes), as at small strain."""
    du, hoop = _displacement_gradient(problem, u, points)
    if problem.mesh.dim == 1:
        return du[:, 0, :1]
    plane = [du[:, 0, 0], du[:, 1, 1], du[:, 0, 1] + du[:, 1, 0]]
    return np.column_stack(plane if hoop is None else plane + [hoop])


def _finite_laws(problem, u, c, points) -> dict:
    """Rung 2's generated laws (:mod:`hydrolab.model.generated_finite`) at points, with the
    gradient H's five components ``h`` (n_p, 5) and the points' c (n_p,)."""
    m = problem.material
    cells, n, g = located = _gradients_at(problem, points)
    du, hoop = _displacement_gradient(problem, u, points, located)
    h = np.column_stack([du[:, 0, 0], du[:, 0, 1], du[:, 1, 0], du[:, 1, 1],
                         np.zeros(len(du)) if hoop is None else hoop])
    c_e = c[problem.mesh.cells[cells]]
    c_p, grad_c = np.einsum("pa,pa->p", n, c_e), np.einsum("pa,pai->pi", c_e, g)
    out = finite_law.excess(*h.T, c_p, grad_c[:, 0], grad_c[:, 1], m.lam, m.mu, m.chi * m.RT, m.c0)
    return out | {"h": h, "c": c_p, "g": grad_c}


def _finite_cauchy(problem, u, c, points) -> np.ndarray:
    """Rung 2's Cauchy stress σ = P Fᵀ / J in 2D (Voigt, the code's order), P = σ_lin + the
    generated excess."""
    m = problem.material
    f = _finite_laws(problem, u, c, points)
    h = f["h"]
    eps = np.column_stack([h[:, 0], h[:, 1] + h[:, 2], h[:, 3], h[:, 4]])    # xx, 2xy, yy, zz
    tr = eps[:, 0] + eps[:, 2] + eps[:, 3]
    lin = lambda e: m.lam * tr + 2 * m.mu * e + m.chi * m.RT * f["c"]
    p = f["stress"] + np.column_stack([lin(eps[:, 0]), m.mu * eps[:, 1], m.mu * eps[:, 1],
                                       lin(eps[:, 2]), lin(eps[:, 3])])
    F = np.zeros((len(h), 3, 3))
    F[:, 0, 0], F[:, 0, 1], F[:, 1, 0], F[:, 1, 1], F[:, 2, 2] = (1 + h[:, 0], h[:, 1], h[:, 2],
                                                               1 + h[:, 3], 1 + h[:, 4])
    P = np.zeros_like(F)
    P[:, 0, 0], P[:, 0, 1], P[:, 1, 0], P[:, 1, 1], P[:, 2, 2] = p.T
    sig = P @ np.transpose(F, (0, 2, 1)) / np.linalg.det(F)[:, None, None]
    plane = [sig[:, 0, 0], sig[:, 1, 1], sig[:, 0, 1]]
    return np.column_stack(plane + ([sig[:, 2, 2]] if problem.case.axisymmetric else []))


def stress(problem, u: np.ndarray, c: np.ndarray, points) -> np.ndarray:
    """Total stress σ = C ε + χ RT β c m at points (Voigt, Pa, in :func:`strain`'s order):
    (n_p, 1), (n_p, 3), or (n_p, 4) with the hoop stress σ_θθ last on a body of revolution.
    For model = "finite-strain" the Cauchy stress (true stress, per current area) of rung 2;
    in 1D it equals the nominal stress P_el + χRTc (the lateral area does not change)."""
    if problem.model == "finite-strain" and problem.mesh.dim == 2:
        return _finite_cauchy(problem, u, c, points)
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
    """J = −D ∇c at points: (n_p, dim) in mol/(m² s).  For model = "finite-strain" the flux
    per reference area (nominal), which needs ``u``: −D (∂c/∂X) / λ with λ = 1 + ∂u/∂X in 1D,
    −D J C⁻¹ ∇_X c in 2D (:mod:`hydrolab.problem.finite_plane`)."""
    cells, _, g = _gradients_at(problem, points)
    flux = -problem.material.D * np.einsum("pa,pai->pi", c[problem.mesh.cells[cells]], g)
    if problem.model != "finite-strain":
        return flux
    if u is None:
        raise InputError("ion_flux: u = None is out of range for model = 'finite-strain': "
                         "allowed the displacement (the flux per reference area depends on "
                         "the deformation)")
    if problem.mesh.dim == 2:
        return flux - problem.material.D * _finite_laws(problem, u, c, points)["flux"]
    return flux / (1 + strain(problem, u, points))
