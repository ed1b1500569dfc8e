"""The well-posedness guard, judged on the discrete problem's own constraints.

Eliminating u from equilibrium (31), K_s u = −χRTβ M c, leaves the storage of (32):

    S_h = X − χ RT c0 β² Mᵀ K_s⁻¹ M      (u's Dirichlet dofs held at zero)

For "swelling" (χ = −1) S_h ≥ X: always positive.  For "printed" (χ = +1) the coupling
removes storage, and the problem is ill posed (a backward diffusion) when S_h is not positive
definite.  Its smallest eigenvalue relative to the mass matrix, s_h = λ_min(S_h, X0), is the
discrete counterpart of the continuum storage 1 − RT c0/M, with M the modulus the scene's
constraints leave (λ+2μ for a laterally confined column, λ+μ for a free plane-strain plate):
a uniform c is an exact discrete mode wherever its strain is uniform.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse.linalg as spla

from ..fem.ties import tie_matrix
from .plates import plate_dofs
from ..errors import InputError
from ..sizes import DENSE_UP_TO

TOLERANCE = 1e-9             # s_h must exceed this (a storage at the bound is refused)


def discrete_storage(blocks, fixed_u: np.ndarray, rt_c0: float, capacity: float,
                     ties=()) -> float:
    """s_h = λ_min(S_h, X0) (dimensionless) for the "printed" convention, X0 = X / capacity
    the plain mass matrix: capacity − RT c0 β² λ_max(Mᵀ K_s⁻¹ M, X0).

    ``fixed_u``: indices of u's Dirichlet dofs; ``rt_c0`` = RT c0 (Pa); ``ties``: groups of
    u dofs that share one value (rigid plates), condensed as in the solver.  One factorization
    of K_s, then a dense eigensolve (small meshes) or Lanczos iterations.
    """
    n_u = blocks.K_s.shape[0]
    free = np.setdiff1d(np.arange(n_u), fixed_u)
    tie = tie_matrix(free, ties)
    k = blocks.K_s[free][:, free]
    m = blocks.M[free]
    if tie is not None:
        k, m = tie.T @ k @ tie, tie.T @ m
    k, m = k.tocsc(), m.tocsc()
    x0 = (blocks.X / capacity).tocsc()
    scale = rt_c0 * blocks.beta**2
    solve = spla.factorized(k)
    n = x0.shape[0]
    if n <= DENSE_UP_TO:
        g = m.T @ np.column_stack([solve(col) for col in m.toarray().T]) if m.shape[1] else np.zeros((0, 0))
        g = 0.5 * (g + g.T)
        mu = sla.eigh(g, x0.toarray(), eigvals_only=True)[-1]
    else:
        op = spla.LinearOperator((n, n), matvec=lambda v: m.T @ solve(m @ v), dtype=float)
        mu = spla.eigsh(op, k=1, M=x0, which="LA", tol=1e-8, return_eigenvectors=False)[0]
    return float(capacity - scale * mu)


def check_well_posed(problem) -> None:
    """Refuse a "printed" problem whose discrete storage is not positive (see the module
    docstring), naming the storage, the modulus it corresponds to and RT c0."""
    m = problem.material
    if m.chi < 0:                                   # "swelling": S_h ≥ X
        return
    _, beta, capacity = problem.case.factors(m)
    modulus, name = problem.case.continuum_modulus(m)
    detail = (f"RT*c0 = {m.RTc0:.6g} Pa; for a body free of constraints ({problem.case.name}, "
              f"{name}) the modulus is {modulus:.6g} Pa")
    if capacity <= TOLERANCE:
        raise InputError(f"ill-posed: convention='printed' needs RT*c0 < λ+2μ in plane stress "
                         f"(capacity 1 − RT*c0/(λ+2μ) = {capacity:.4g}); {detail}. "
                         "Lower c0 or T, raise E, or use convention='swelling'.")
    fixed = problem.fixed_displacement_dofs()
    s_h = discrete_storage(problem.blocks, fixed, m.RTc0, capacity, plate_dofs(problem))
    if s_h <= TOLERANCE:
        raise InputError(
            f"ill-posed: convention='printed' needs a positive storage, but this scene's "
            f"constraints leave s_h = {s_h:.4g} (smallest eigenvalue of X − RT c0 β² Mᵀ K_s⁻¹ M "
            f"against X, u eliminated): RT*c0 is not below the modulus the scene leaves, "
            f"RT*c0/(1 − s_h) = {m.RTc0 / (1 - s_h):.6g} Pa; {detail}. "
            "Lower c0 or T, raise E, or use convention='swelling'.")


__all__ = ["check_well_posed", "discrete_storage"]
