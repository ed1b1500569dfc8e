"""Conserved and balanced quantities: the ion content, the dissipated energy, reactions."""
from __future__ import annotations

import numpy as np

from ..fem import kernels
from ..errors import InputError
from ..fem.geometry import congruent_cells, geometry, rule_degree
from ..problem.ladder import excess_for


def ion_content(problem, u: np.ndarray, c: np.ndarray) -> float:
    """∫ (c + c0 ε_v) (mol per m² in 1D, per m of thickness in 2D): the conserved quantity
    of Eq. (20), ε_v the 3D volume strain (in plane stress it includes ε_zz, so the integrand
    is capacity·c + c0 β tr ε; see :mod:`hydrolab.model.constitutive`).  Quadrature as the
    assembly's (one cell for all on uniform meshes); in axisymmetry over the body of
    revolution (mol), with ε_v = ∂u_r/∂r + u_r/r + ∂u_z/∂z.  For a nonlinear rung, the
    content that rung conserves: (c0 + c)(1 + ε_v) − c0, the linear part plus ∫ c ε_v
    (:mod:`hydrolab.problem.ladder`; in 1D at finite strain ε_v = ∂u/∂X, exact)."""
    mesh, axi = problem.mesh, problem.case.axisymmetric
    _, beta, capacity = problem.case.factors(problem.material)
    coords = mesh.nodes[mesh.cells]
    geo = geometry(problem.element, coords if axi else congruent_cells(coords),
                   rule_degree(problem.element, "matrices", axi), axisymmetric=axi)
    b_v = np.einsum("i,eqia->eqa", np.asarray(problem.case.trace), kernels.strain_matrix(geo))
    b_v = np.broadcast_to(b_v, (mesh.n_el,) + b_v.shape[1:])
    w = np.broadcast_to(geo.wdet, (mesh.n_el, geo.wdet.shape[1]))
    c_q = c[mesh.cells] @ geo.N.T                                       # (n_el, nq)
    ue = np.ravel(u)[(mesh.dim * mesh.cells[..., None] + np.arange(mesh.dim)).reshape(mesh.n_el, -1)]
    ev = np.einsum("eqa,ea->eq", b_v, ue)                               # m·B u = ε_v
    linear = float(np.sum(w * (capacity * c_q + problem.material.c0 * beta * ev)))
    excess = excess_for(problem)
    return linear if excess is None else linear + float(excess(np.concatenate([np.ravel(u), c])).sum())


def energy(system, u: np.ndarray, c: np.ndarray) -> float:
    """½ uᵀK_s u + ½ (RT/c0) cᵀX c: the energy the "swelling" convention dissipates (J/m² in
    1D, J/m per unit thickness in 2D); u is (n_nodes,) or (n_nodes, dim).  The quadratic
    energy of the linear model: refused for a nonlinear rung (its free energy is not it)."""
    if system.problem.model != "linear":
        raise InputError(f"energy: model = {system.problem.model!r} is out of range: allowed "
                         "'linear' (½ uᵀK_s u + ½ (RT/c0) cᵀX c is the linear model's energy)")
    mat = system.problem.material
    u = np.ravel(u)
    return 0.5 * float(u @ (system.K_s @ u)) + 0.5 * mat.RT / mat.c0 * float(c @ (system.X @ c))


def internal_forces(system, u: np.ndarray, c: np.ndarray) -> np.ndarray:
    """The internal forces of (31), (n_u,) in N (per m² in 1D, per m of thickness in 2D):
    K_s u + χRTβ M c, and for model = "finite-strain" rung 2's excess row ∫ φ' (P_el − (λ+2μ) ε)."""
    y_u = np.ravel(u)
    forces = system.K_s @ y_u + system.coupling * (system.M @ c)
    excess = excess_for(system.problem)
    if excess is not None and excess.has_equilibrium:
        forces = forces + excess.equilibrium(np.concatenate([y_u, c]))
    return forces


def reaction(system, u: np.ndarray, c: np.ndarray, boundary: str, t: float) -> np.ndarray:
    """Total force (dim,) that the supports of ``boundary`` exert (N/m² in 1D, N/m per unit
    thickness in 2D): the residual of (31), :func:`internal_forces` − F_s, summed over its
    nodes."""
    f_s, _ = system.loads(t)
    r = internal_forces(system, u, c) - f_s
    dim = system.problem.mesh.dim
    nodes = system.problem.mesh.boundaries[boundary]
    return np.array([r[dim * nodes + k].sum() for k in range(dim)])
