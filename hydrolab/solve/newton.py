"""Newton's method for the nonlinear rungs of the model ladder, inside the linear model's
time schemes.

A scheme's step is linear in everything but the content of the new level: with the step
matrix A (the linear model's, factored once per step size) and the right-hand side b, a
step solves

    R(y) = A y + [0; a n(y)] − b = 0,     y[fixed] = g,

n the excess content (:class:`~hydrolab.problem.ladder.ExcessContent`) and a the scheme's
capacity coefficient (1 for θ, a0 for BDF2).  ``method="full"`` factors the tangent
A + [0; a ∂n/∂y] at every iteration (quadratic convergence); ``"chord"`` factors it once per
step, at the step's first iterate, and reuses it (linear convergence, fast: the tangent moves
little within a step); ``"modified"`` reuses A's factorisation (no new factorisation; linear convergence, at a rate that grows with
|c|/c0 and |ε_v|).  Far from the root (relative update above :data:`FAR`) a backtracking line
search halves the step while ‖R‖ does not fall.
"""
from __future__ import annotations

import numbers
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.sparse as sp

from .linsolve import Factorized
from .stepping import Operators
from ..errors import InputError

METHODS = ("full", "chord", "modified")
#: relative updates above this are "far" from the root: only there does the line search act
#: (near it, the residual's round-off floor, ~1e-8 of its first value, would stall it)
FAR = 1e-4


class NewtonError(RuntimeError):
    """Newton's method did not converge in a step (the message names the step, the time and
    the residual)."""


@dataclass(frozen=True)
class Newton:
    """Options: ``method`` "full", "chord" or "modified" (module docstring); ``tol`` on the
    relative update (max of ‖δu‖∞/(U0 + ‖u‖∞) and ‖δc‖∞/(c0 + ‖c‖∞), U0 the free-swelling
    displacement of the reference content: ``NonlinearOperators._relative``); ``max_iter``
    iterations per step;
    ``line_search`` backtracking (at most 6 halvings)."""

    method: str = "full"
    tol: float = 1e-10
    max_iter: int = 30
    line_search: bool = True

    def __post_init__(self):
        if self.method not in METHODS:
            raise InputError(f"newton method = {self.method!r} is out of range: allowed one "
                             f"of {METHODS}")
        if not (isinstance(self.tol, numbers.Real) and 0 < self.tol < 1):
            raise InputError(f"newton tol = {self.tol!r} is out of range: allowed 0 < tol < 1")
        if not (isinstance(self.max_iter, numbers.Integral) and self.max_iter >= 1):
            raise InputError(f"newton max_iter = {self.max_iter!r} is out of range: allowed "
                             "an integer >= 1")


def as_newton(newton) -> Newton:
    """A :class:`Newton` from itself or from a method name."""
    return newton if isinstance(newton, Newton) else Newton(method=newton)


class NonlinearOperators(Operators):
    """:class:`Operators` whose content is ``capacity @ y + excess(y)`` and whose step
    solve is Newton's method.  ``log``, if a list, receives one dict per step: ``step``,
    ``t``, ``iterations``, ``residuals`` (‖R‖₂ of the row-scaled free rows, before each
    iteration and at the end), ``updates`` (each iteration's relative update, see
    :class:`Newton`) and ``factorizations`` (new ones in the step)."""

    def __init__(self, system, excess, newton: Newton, solver: str = "auto", log=None):
        super().__init__(system, solver)
        self.excess, self.newton, self.log = excess, newton, log
        self._matrices: dict = {}

    def content(self, *terms: tuple[float, np.ndarray]) -> np.ndarray:
        return sum(w * (self.products["capacity"] @ y + self.excess(y)) for w, y in terms)

    def diffusion_of(self, y: np.ndarray) -> np.ndarray:
        extra = self.excess.diffusion(y) if self.excess.has_diffusion else 0.0
        return self.products["diffusion"] @ y + extra

    def release_size(self, dt: float) -> list:
        keys = super().release_size(dt)
        for key in keys:
            self._matrices.pop(key, None)
        return keys

    def solve(self, key, build, rhs_u, rhs_c, t1: float, theta_u: float = 1.0, a: float = 1.0,
              solver: str | None = None, w_diffusion: float = 0.0, guess=None,
              size: float | None = None) -> np.ndarray:
        rows = self.rows(theta_u, a)
        weights = (theta_u, a, w_diffusion)
        rhs = rows * np.concatenate([rhs_u, rhs_c])
        g = self.system.fixed_values(t1)
        lin = self.linear
        if key not in self._matrices:               # the row-scaled step matrix, built once
            self._matrices[key] = self._scaled(build(), rows)
        a_mat = self._matrices[key]
        scaled = lambda: a_mat                      # what the linear factorisation factors
        ones = np.ones(rhs.size)
        # predictor: one modified step from the last state, on the linear factorisation
        start = np.zeros(rhs.size) if guess is None else guess
        y = lin.solve(key, scaled, rhs - rows * self._nonlinear(start, weights), g, ones, solver,
                      size=size)
        residual = lambda v: lin.reduce((a_mat @ v + rows * self._nonlinear(v, weights) - rhs)[lin.free])
        y, record = self._iterate(y, residual, key, scaled, ones, rows, weights, a_mat, t1)
        if self.log is not None:
            self.log.append(record)
        return y

    def _nonlinear(self, y: np.ndarray, weights) -> np.ndarray:
        """[θ_u e(y); a n(y) + w_d d(y)]: the excess rows, weighted as the step matrix's
        (the equilibrium row's 1/θ_u scale is in the row scales)."""
        theta_u, a, w_d = weights
        ex = self.excess
        out = np.zeros(y.size)
        out[self.n_u:] = a * ex(y)
        if ex.has_equilibrium:
            out[: self.n_u] = theta_u * ex.equilibrium(y)
        if ex.has_diffusion:
            out[self.n_u:] += w_d * ex.diffusion(y)
        return out

    def _iterate(self, y, residual, key, scaled, ones, rows, weights, a_mat, t1):
        lin, opt, free = self.linear, self.newton, self.linear.free
        r = residual(y)
        norms, updates, n_fact, chord = [float(np.linalg.norm(r))], [], 0, None
        for it in range(1, opt.max_iter + 1):
            if not np.all(np.isfinite(r)):
                raise NewtonError(f"{self._where(t1)}: the residual is not "
                                  f"finite at Newton iteration {it} (the state left the model's "
                                  "range: at finite strain, a stretch 1 + ∂u/∂X at or below zero); "
                                  "try smaller steps or a smaller load")
            if opt.method == "full" or (opt.method == "chord" and chord is None):
                jac = self.plan.csr(a_mat.data + rows[self.plan.row_of] * self._tangent(y, weights))
                chord = Factorized(lin.reduced(jac)[0], "lu", overwrite=True)
                n_fact += 1
            if opt.method in ("full", "chord"):
                delta = -lin.expand(chord.solve(r))
            else:
                delta = -lin.expand(lin.factored(key, scaled, ones)[0].solve(r))
            updates.append(self._relative(delta, y))
            done = updates[-1] <= opt.tol                     # judged on the full step
            far = updates[-1] > FAR                           # search only far from the root
            y, r = self._search(y, delta, r, residual, line_search=opt.line_search and far)
            norms.append(float(np.linalg.norm(r)))
            if not np.all(np.isfinite(y)):
                break
            if done:
                return y, dict(step=self.step_index, t=t1, iterations=it, residuals=norms,
                               updates=updates, factorizations=n_fact)
        raise NewtonError(f"{self._where(t1)}: Newton ({opt.method}) did "
                          f"not converge in {opt.max_iter} iteration(s); residual norm "
                          f"{norms[-1]:.3e} (it was {norms[0]:.3e} at the start of the step); "
                          + ("try smaller steps or more iterations" if opt.method == "full"
                             else "try smaller steps, more iterations or method='full'"))

    def _where(self, t1: float) -> str:
        """The step a message names: step k (t = ...), or the undrained response (step 0)."""
        if self.step_index == 0:
            return "the undrained response to the sudden load (t = 0+ of the first time)"
        return f"step {self.step_index} (t = {t1:.6g} s)"

    def _scaled(self, a: sp.csr_matrix, rows: np.ndarray) -> sp.csr_matrix:
        """diag(rows) A on the plan's pattern (every step matrix is on it: the tangents built
        from it share its pattern, and so the solvers' gathers)."""
        if not self.plan.is_pattern_of(a):
            raise RuntimeError("a step matrix off the problem's sparsity plan")
        return self.plan.csr(rows[self.plan.row_of] * a.data)

    def _tangent(self, y: np.ndarray, weights) -> np.ndarray:
        """The derivative of :meth:`_nonlinear` as values on the plan, (nnz,): the excess
        terms' blocks weighted as the step matrix's rows."""
        theta_u, a, w_d = weights
        ex = self.excess
        parts = [(a, ex.content_blocks(y))]
        if ex.has_equilibrium:
            parts.append((theta_u, ex.equilibrium_blocks(y)))
        if ex.has_diffusion:
            parts.append((w_d, ex.diffusion_blocks(y)))
        blocks: dict = {}
        for w, part in parts:
            for key, values in part.items():
                blocks[key] = blocks.get(key, 0.0) + w * values
        return self.plan.place(blocks)

    def _search(self, y, delta, r, residual, line_search: bool):
        """y + α δ (δ on the free dofs) with α halved (at most 6 times) while ‖R‖ does not
        fall enough (Armijo, 1e-4); returns the new y and its residual: the first trial that
        passes, or else the trial of smallest ‖R‖ (not merely the last one tried)."""
        free, alpha = self.linear.free, 1.0
        norm0 = np.linalg.norm(r)
        best = None
        for _ in range(7 if line_search else 1):
            trial = y.copy()
            trial[free] += alpha * delta
            r_trial = residual(trial)
            norm = np.linalg.norm(r_trial)
            if norm <= (1 - 1e-4 * alpha) * norm0:
                return trial, r_trial
            if best is None or norm < best[0]:
                best = (norm, trial, r_trial)
            alpha /= 2
        return best[1], best[2]

    def _relative(self, delta: np.ndarray, y: np.ndarray) -> float:
        """max(‖δu‖∞/(U0 + ‖u‖∞), ‖δc‖∞/(c0 + ‖c‖∞)) for δ on the free dofs.  U0, the
        displacement's counterpart of c0, is the free-swelling strain of the reference
        content over the body, |χ| RT c0/(λ+2μ) × its largest extent: the equilibrium row
        holds terms of that size, so u's round-off is relative to it (without it a tiny first
        step, u ~ 1e-11 m, stalls at δu/u ~ 1e-10)."""
        step = np.zeros(y.size)
        step[self.linear.free] = delta
        n_u, m = self.n_u, self.system.problem.material
        du, dc = np.abs(step[:n_u]).max(initial=0.0), np.abs(step[n_u:]).max()
        u = np.abs(y[:n_u]).max(initial=0.0)
        return max(du / (self._u0 + u), dc / (m.c0 + np.abs(y[n_u:]).max()))

    @cached_property
    def _u0(self) -> float:
        m, nodes = self.system.problem.material, self.system.problem.mesh.nodes
        return abs(m.swelling_strain) * float(np.ptp(nodes, axis=0).max())


def equilibrate(ops: NonlinearOperators, y: np.ndarray, t0: float) -> np.ndarray:
    """The displacement (n_u,) in equilibrium with y's concentration at t0 under a nonlinear
    equilibrium row, by Newton from y's (linear) displacement; y's own if the row is linear."""
    ex, n_u = ops.excess, ops.n_u
    if not ex.has_equilibrium:
        return y[:n_u].copy()
    s = ops.system
    fixed = s.fixed()
    free = np.setdiff1d(np.arange(n_u), fixed[fixed < n_u])
    f_s, _ = s.loads(t0)
    y = y.copy()
    for it in range(ops.newton.max_iter):
        with np.errstate(invalid="ignore", divide="ignore"):    # J <= 0: judged just below
            r = (s.K_s @ y[:n_u] + s.coupling * (s.M @ y[n_u:]) + ex.equilibrium(y) - f_s)[free]
        if not np.all(np.isfinite(r)):
            break
        jac = (s.K_s + ex.equilibrium_jacobian(y)[:, :n_u]).tocsc()[:, free].tocsr()[free]
        delta = -Factorized(jac, "lu").solve(r)
        y[free] += delta
        u_max = np.abs(y[:n_u]).max()
        if not np.all(np.isfinite(y)):
            break
        if np.abs(delta).max() <= ops.newton.tol * max(u_max, 1e-300):
            return y[:n_u]
    m = s.problem.material
    raise NewtonError(f"initial state (t = {t0:.6g} s): Newton did not find the equilibrium "
                      f"in {ops.newton.max_iter} iteration(s) (a stretch at or below zero, or a load "
                      "beyond what the material can carry: at finite strain in plane strain a free "
                      f"corner holding c above about μ/RT = {m.mu / m.RT:.4g} mol/m³ has no "
                      "equilibrium, the neo-Hookean network's biaxial stress being bounded by "
                      "about μ (a coarse mesh may still find one a little above it); "
                      "initial_equilibrium = 'undrained' starts from the undeformed body instead)")
