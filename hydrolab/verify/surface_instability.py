"""The surface instability of a gel layer swelling on a rigid base, seen by rung 2's tangent.

A layer of width W and depth H on a rigid base (u = 0 at Y = 0), on rollers at X = 0 and
X = W (u_x = 0: the modes u_x ∝ sin(nπX/W), u_y ∝ cos(nπX/W), wavelength 2W/n), free on top, in a
bath c_b: it swells in its thickness only, u = (0, (λ − 1) Y) with P_el(λ) = RT c_b (the 1D
layer's balance), exactly for every element.  At that state the drained tangent of the
equilibrium row (c held by the bath) is K_s plus rung 2's excess block; it is symmetric (the
gel is hyperelastic at fixed c, :mod:`hydrolab.derive.surface`) and positive definite until
a surface mode appears.  :func:`critical_stretch` finds the swelling stretch at which its
smallest eigenvalue reaches zero; for a deep layer (H ≫ W) it tends, as the mesh is refined, to
the critical stretch of Biot's analysis of the half-space.  The linear model's tangent is K_s
at every λ: it never loses definiteness.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse.linalg as spla
from scipy.optimize import brentq

from ..fem.elements import get
from ..mesh import rectangle
from ..model import Material
from ..problem import Dirichlet, Problem
from ..problem.finite_plane import FiniteStrain2D
from ..problem.system import assemble_system


def bath_for(stretch: float, material: Material) -> float:
    """c_b (mol/m³) that swells a laterally confined layer to ``stretch``: σ_YY = 0 with
    the neo-Hookean P_el(λ) = μ (λ − 1/λ) + Λ ln λ / λ = RT c_b (the swelling convention)."""
    m = material
    return (m.mu * (stretch - 1 / stretch) + m.lam * np.log(stretch) / stretch) / m.RT


def layer(stretch: float, n_x: int, element: str = "q9", width: float = 1e-3, depth_ratio: float = 4.0,
          material: Material | None = None, model: str = "finite-strain") -> tuple:
    """The layer's problem (n_x × depth_ratio·n_x cells) and its swollen state y (n_u + n_c,)."""
    m = material or Material()
    c_b = bath_for(stretch, m)
    p = Problem(rectangle(width, depth_ratio * width, n_x, int(depth_ratio * n_x), element), get(element), m,
                model=model, dirichlet=(Dirichlet("ux", "left", 0.0), Dirichlet("ux", "right", 0.0),
                                        Dirichlet("ux", "bottom", 0.0), Dirichlet("uy", "bottom", 0.0),
                                        Dirichlet("c", "top", c_b)))
    u = np.zeros_like(p.mesh.nodes)
    u[:, 1] = (stretch - 1) * p.mesh.nodes[:, 1]
    return p, np.concatenate([u.ravel(), np.full(p.mesh.n_nodes, c_b)])


def tangent(problem, y: np.ndarray):
    """The drained tangent of the equilibrium row on the free displacement dofs (CSC, N/m per
    m of thickness): K_s, plus rung 2's excess block for model = "finite-strain"."""
    system = assemble_system(problem)
    k = system.K_s
    if problem.model == "finite-strain":
        k = k + FiniteStrain2D(problem).equilibrium_jacobian(y)[:, :system.n_u]
    fixed = system.fixed()
    free = np.setdiff1d(np.arange(system.n_u), fixed[fixed < system.n_u])
    return k.tocsr()[free][:, free].tocsc()


def smallest_eigenvalue(k, shift: float | None = None) -> float:
    """The smallest (algebraic) eigenvalue of the symmetric ``k``: shift-invert about a shift
    below every eigenvalue (default −Σ|k_ii|, Gershgorin's bound)."""
    shift = -float(np.abs(k.diagonal()).sum()) if shift is None else shift
    return float(spla.eigsh(k, k=1, sigma=shift, which="LM", return_eigenvectors=False)[0])


def critical_stretch(n_x: int, element: str = "q9", bracket=(1.2, 2.5), **kw) -> float:
    """The swelling stretch at which the layer's drained tangent first loses positive
    definiteness (its smallest eigenvalue's root in ``bracket``)."""
    f = lambda s: smallest_eigenvalue(tangent(*layer(s, n_x, element, **kw)))
    return brentq(f, *bracket, xtol=1e-12)


__all__ = ["bath_for", "critical_stretch", "layer", "smallest_eigenvalue", "tangent"]
