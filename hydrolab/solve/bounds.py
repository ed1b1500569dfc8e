"""The time-step bound below which a consistent capacity breaks the discrete maximum principle.

The conservation rows of a θ step read (S X + θΔt K_c) c_{n+1} = …, with S the storage of
the reduced equation (S = 1 − χRTc0/(λ+2μ): the short-wavelength, laterally constrained
response).  Overshoot and negative concentrations are excluded when this matrix is an
M-matrix, i.e. every off-diagonal S X_ij + θΔt K_ij ≤ 0.  Where X_ij > 0 and K_ij < 0 that
needs Δt ≥ S X_ij / (θ (−K_ij)); for linear elements in 1D, X_ij = h/6 and K_ij = −D/h give
Δt ≥ S h² / (6 θ D) (Thomée, *Galerkin FEM for Parabolic Problems*, §15; Fujii 1973).  In 1D
the exact bound, with u eliminated, is :func:`line2_bound`: a lumped X removes the h/6 but
the coupling keeps a positive off-diagonal for "swelling", so lumping needs Δt ≥ a h²/(4θD).
The 2D warning uses the S estimate for a consistent X only (a limitation: no 2D warning for
lumped X).  Quadratic elements have pairs with X_ij > 0 and K_ij ≥ 0: no Δt makes them
monotone (the bound is infinite, and no warning is given).
"""
from __future__ import annotations

import warnings

import numpy as np
import scipy.sparse as sp


class MonotonicityWarning(UserWarning):
    """Δt, h and the capacity violate the derived monotonicity bound."""


def storage(material) -> float:
    """S = 1 − χ RT c0 / (λ + 2μ)."""
    return material.storage(material.oedometric)


def line2_bound(material, h: float, theta: float = 1.0, capacity: str = "consistent") -> float:
    """The exact bound for linear elements in 1D, with u eliminated.

    Equilibrium makes the strain of each element ε_e = −χRT c̄_e/(λ+2μ) (c̄_e its mean c),
    so c0 Mᵀu adds a (h/4) to both the diagonal and the off-diagonal of each element's
    capacity, a = −χRTc0/(λ+2μ).  The off-diagonal h/6 + a h/4 − θΔt D/h ≤ 0 needs
    Δt ≥ (h²/(θ D)) (1/6 + a/4); a lumped X removes the h/6 but not the coupling's a h/4, so
    "swelling" (a > 0) still needs Δt ≥ (h²/(θ D)) a/4.
    """
    a = -material.chi * material.RTc0 / material.oedometric
    x_part = 1 / 6 if capacity == "consistent" else 0.0
    return max(0.0, h**2 / (theta * material.D) * (x_part + a / 4))


def monotone_step_bound(X: sp.spmatrix, K_c: sp.spmatrix, s: float, theta: float = 1.0) -> float:
    """Smallest Δt (s) for which S X + θΔt K_c has no positive off-diagonal entry (inf if none;
    0 if X is diagonal)."""
    x = sp.coo_matrix(X)
    off = x.row != x.col
    rows, cols, xv = x.row[off], x.col[off], x.data[off]
    pos = xv > 0
    if not pos.any():
        return 0.0
    k = np.asarray(K_c.tocsr()[rows[pos], cols[pos]]).ravel()
    if np.any(k >= 0):
        return float("inf")
    return float(np.max(s * xv[pos] / (theta * (-k))))


def warn_if_not_monotone(system, dt_min: float, theta: float, capacity: str) -> None:
    """Warn (:class:`MonotonicityWarning`) when the smallest step ``dt_min`` (s) is below the
    bound: :func:`line2_bound` for linear elements in 1D, else :func:`monotone_step_bound`
    with the laterally constrained storage S for a consistent capacity (an estimate)."""
    if theta == 0:
        return
    problem = system.problem
    if problem.mesh.dim == 1 and problem.element.order == 1:
        x = problem.mesh.nodes[:, 0]
        bound = line2_bound(problem.material, np.diff(np.sort(x)).max(), theta, capacity)
    elif capacity == "consistent":
        bound = monotone_step_bound(system.X, system.K_c, storage(problem.material), theta)
    else:
        return
    if np.isfinite(bound) and dt_min < bound:
        remedy = ("use capacity='lumped' or steps of at least the bound"
                  if capacity == "consistent" else "use steps of at least the bound")
        caveat = ("" if problem.mesh.dim == 1 else
                  " (in 2D the bound is an estimate, and the coupled solution itself can leave "
                  "the range of its loads: compare with a finer run in space and time)")
        warnings.warn(f"dt = {dt_min:.4g} s is below {bound:.4g} s, the step under which a "
                      f"{capacity} capacity lets c overshoot or go negative near sudden loads; "
                      f"{remedy}{caveat}", MonotonicityWarning, stacklevel=3)
