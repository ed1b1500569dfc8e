"""Time stepping of C ẏ + K y = F (Eqs. (31)-(32)) as generators of ``(t, State)``.

Schemes (``scheme=``):

* ``"backward-euler"``, ``"crank-nicolson"``, ``"theta"`` (with ``theta=``): θ on the
  conservation rows, equilibrium (31) enforced at t_{n+1} — the usual choice for this
  differential-algebraic system.
* ``"bdf2"``: variable-step BDF2, started by one backward-Euler step.
* ``"paper-printed"``: Eq. (38) literally: θ on both rows, −X on the right and the printed
  K_c = −∫ B_cᵀ D B_c, load vector at t_{n+1}.  Kept to show what it does (it is unstable:
  see ``04_fe_1d``).  The coupling sign is the material's: use
  ``Material(convention="printed")`` for the +RT M printed in (38).
* ``"paper-corrected"``: Eq. (38) with θ on both rows but the signs derived in
  ``03_weak_form`` (+X, K_c = +∫ B_cᵀ D B_c).

The step matrix is factored once per distinct step size (and BDF2 step ratio) and reused;
a step size within 1e-12 (relative) of one already seen counts as that one (``np.linspace``
grids differ in the last bits), and the step then uses the size seen first.  The same code serves 1D and 2D systems.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Iterator

import numpy as np
import scipy.sparse as sp

from .bounds import MonotonicityWarning, line2_bound, monotone_step_bound, storage
from .linsolve import Factorized
from .system import assemble_system

SCHEMES = ("backward-euler", "crank-nicolson", "theta", "bdf2", "paper-printed",
           "paper-corrected")


@dataclass(frozen=True)
class State:
    """Nodal displacement u (m), (n_nodes,) in 1D or (n_nodes, 2) in 2D, and concentration
    increment c (mol/m³), (n_nodes,)."""

    u: np.ndarray
    c: np.ndarray

    @property
    def y(self) -> np.ndarray:
        return np.concatenate([self.u.ravel(), self.c])


class _Blocks:
    """The row blocks of the system, (n, 2n) each, built once."""

    def __init__(self, s, k_sign: float = 1.0):
        zero = sp.csr_matrix((s.n_c, s.n_u))
        self._system = s
        self.equilibrium = sp.hstack([s.K_s, s.coupling * s.M]).tocsr()
        self.capacity = sp.hstack([s.storage_coupling * s.M.T, s.X]).tocsr()
        self.diffusion = sp.hstack([zero, k_sign * s.K_c]).tocsr()

    @property
    def capacity_printed(self):
        """[c0 Mᵀ, −X]: the right-hand side of the printed (38), built when asked for."""
        if not hasattr(self, "_printed"):
            s = self._system
            self._printed = sp.hstack([s.storage_coupling * s.M.T, -s.X]).tocsr()
        return self._printed


class _DirichletSolver:
    """Solves A y = b with y[fixed] = g by elimination; factors each distinct A once.

    ``rows`` (n_total,) scales the rows of A and b so that the free block is symmetric (see
    :mod:`hydrolab.linsolve`); ``solver`` names the factorization.
    """

    def __init__(self, n_total: int, fixed: np.ndarray, solver: str = "auto", n_u: int = 0):
        self.fixed = fixed
        self.free = np.setdiff1d(np.arange(n_total), fixed)
        self.solver, self.n_u_free = solver, int(np.sum(self.free < n_u))
        self._factors: dict = {}
        self._sizes: list[float] = []
        self.n_factorizations = 0

    def canonical(self, dt: float) -> float:
        """The first step size seen within 1e-12 (relative) of ``dt``, or ``dt`` itself."""
        for known in self._sizes:
            if abs(dt - known) <= 1e-12 * known:
                return known
        self._sizes.append(dt)
        return dt

    def solve(self, key, build, rhs: np.ndarray, g: np.ndarray, rows=None) -> np.ndarray:
        rows = np.ones(rhs.size) if rows is None else rows
        if key not in self._factors:
            a = (sp.diags(rows) @ build()).tocsc()
            a_fd = a[:, self.fixed].tocsr()[self.free]
            a = a[:, self.free].tocsr()[self.free]
            self._factors[key] = (Factorized(a, self.solver, self.n_u_free), a_fd)
            del a                                   # only the factors are kept
            self.n_factorizations += 1
        lu, a_fd = self._factors[key]
        y = np.empty(rhs.size)
        y[self.fixed] = g
        y[self.free] = lu.solve((rows * rhs)[self.free] - a_fd @ g)
        return y


def _rows(system, th_u: float, capacity_coefficient: float) -> np.ndarray:
    """Row scales that make the step matrix symmetric: 1/θ_u on (31), χRT/(a c0) on (32)."""
    s_c = system.coupling / (capacity_coefficient * system.storage_coupling)
    return np.concatenate([np.full(system.n_u, 1.0 / th_u), np.full(system.n_c, s_c)])


def initial_state(system, t0: float = 0.0) -> State:
    """c from the problem's initial concentration (Dirichlet values at t0 imposed) and the
    displacement in equilibrium with it, K_s u = F_s(t0) − χ RT M c (Eq. (31))."""
    n = system.n_u
    c = system.initial_c()
    fixed, g = system.fixed(), system.fixed_values(t0)
    c[fixed[fixed >= n] - n] = g[fixed >= n]
    f_s, _ = system.loads(t0)
    solver = _DirichletSolver(n, fixed[fixed < n])
    u = solver.solve("u", lambda: system.K_s, f_s - system.coupling * (system.M @ c), g[fixed < n])
    return State(u.reshape(system.u_shape), c)


def _warn_if_not_monotone(system, dt_min: float, theta: float, capacity: str) -> None:
    """Warn when the smallest step is below the bound of :mod:`hydrolab.bounds`."""
    if theta == 0:
        return
    problem = system.problem
    if problem.mesh.dim == 1 and problem.element.order == 1:
        x = problem.mesh.nodes[:, 0]
        bound = line2_bound(problem.material, np.diff(np.sort(x)).max(), theta, capacity)
    elif capacity == "consistent":   # an estimate: the laterally constrained storage S
        bound = monotone_step_bound(system.X, system.K_c, storage(problem.material), theta)
    else:
        return
    if np.isfinite(bound) and dt_min < bound:
        warnings.warn(f"dt = {dt_min:.4g} s is below {bound:.4g} s, the step under which a "
                      f"{capacity} capacity lets c overshoot or go negative near sudden loads; "
                      + ("use capacity='lumped' or steps of at least the bound"
                         if capacity == "consistent" else "use steps of at least the bound"),
                      MonotonicityWarning, stacklevel=3)


def check_finite(y: np.ndarray, n_u: int, step: int, t: float) -> None:
    """Raise FloatingPointError naming the step, the time and the field if y has NaN or Inf."""
    bad = {name: int(np.sum(~np.isfinite(part))) for name, part in (("c", y[n_u:]), ("u", y[:n_u]))}
    if any(bad.values()):
        where = " and ".join(f"{n} non-finite value(s) in {f}" for f, n in bad.items() if n)
        raise FloatingPointError(f"step {step} (t = {t:.6g} s): {where}; the scheme or the "
                                 "parameters are unstable")


def _check_times(times) -> np.ndarray:
    t = np.asarray(times, dtype=float)
    if t.ndim != 1 or t.size < 2 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise ValueError(f"times (shape {t.shape}) out of range: allowed a 1D array of >= 2 "
                         "finite, strictly increasing times (s)")
    return t


def _theta_for(scheme: str, theta) -> tuple[float, float]:
    """(θ on the equilibrium rows, θ on the conservation rows)."""
    if scheme not in SCHEMES:
        raise ValueError(f"scheme = {scheme!r} is out of range: allowed one of {SCHEMES}")
    fixed = {"backward-euler": 1.0, "crank-nicolson": 0.5, "bdf2": 1.0}
    if scheme in fixed:
        return 1.0, fixed[scheme]
    theta = 0.5 if theta is None else theta
    low_ok = theta > 0 if scheme.startswith("paper") else theta >= 0
    if not (np.isfinite(theta) and low_ok and theta <= 1):
        allowed = "0 < theta <= 1" if scheme.startswith("paper") else "0 <= theta <= 1"
        raise ValueError(f"theta = {theta!r} is out of range: allowed {allowed}")
    return (theta if scheme.startswith("paper") else 1.0), theta


def integrate(problem, times, scheme: str = "backward-euler", theta: float | None = None,
              capacity: str = "consistent", solver: str = "auto",
              startup: int = 0) -> Iterator[tuple[float, State]]:
    """Yield ``(t, State)`` at each of ``times`` (s), the first being the initial state.

    ``solver``: see :mod:`hydrolab.linsolve` (the paper's literal schemes always use "lu");
    ``startup``: the number of first steps taken by backward Euler (e.g. to damp the
    oscillations Crank–Nicolson keeps after a sudden load).

    >>> from hydrolab.problem import layer
    >>> run = integrate(layer(c_b=10.0, n_el=4), [0.0, 1e3, 2e3])
    >>> [round(t) for t, _ in run]
    [0, 1000, 2000]
    """
    t = _check_times(times)
    th_u, th_c = _theta_for(scheme, theta)
    if not (isinstance(startup, (int, np.integer)) and 0 <= startup):
        raise ValueError(f"startup = {startup!r} is out of range: allowed an integer >= 0")
    system = assemble_system(problem, capacity)
    _warn_if_not_monotone(system, np.diff(t).min(), th_c, capacity)
    blocks = _Blocks(system, k_sign=-1.0 if scheme == "paper-printed" else 1.0)
    solver = _DirichletSolver(system.n_u + system.n_c, system.fixed(),
                              "lu" if scheme.startswith("paper") else solver, system.n_u)
    n_u = system.n_u
    state = initial_state(system, t[0])
    yield t[0], state
    y, y_prev = state.y, None
    for k in range(1, t.size):
        dt = solver.canonical(t[k] - t[k - 1])
        with np.errstate(over="ignore", invalid="ignore"):      # check_finite reports it
            y_new = _step(system, blocks, solver, scheme, t, k, dt, y, y_prev, th_u, th_c, startup)
        check_finite(y_new, n_u, k, t[k])
        y_prev, y = y, y_new
        yield t[k], State(y[:n_u].reshape(system.u_shape).copy(), y[n_u:].copy())


def _step(system, blocks, solver, scheme, t, k, dt, y, y_prev, th_u, th_c, startup):
    """The new state y at t[k] (dt = t[k] − t[k−1]) for the chosen scheme."""
    if k <= startup:
        return _theta_step(system, blocks, solver, t[k - 1], dt, y, 1.0, 1.0)
    if scheme == "bdf2" and y_prev is not None:
        dt_prev = solver.canonical(t[k - 1] - t[k - 2])
        return _bdf2_step(system, blocks, solver, t[k], dt, dt_prev, y, y_prev)
    return _theta_step(system, blocks, solver, t[k - 1], dt, y, th_u, th_c,
                       literal=scheme.startswith("paper"), printed=scheme == "paper-printed")



def _theta_step(s, b, solver, t0, dt, y0, th_u, th_c, literal=False, printed=False):
    """One θ step; th_u = 1 enforces equilibrium at t0 + dt.

    ``literal``: the load vector of (38), {F_s; Δt F_c} at t_{n+1}, not θ-weighted.
    ``printed``: −X on the right of the conservation rows, as printed in (38).
    """
    fs1, fc1 = s.loads(t0 + dt)
    fs0, fc0 = (fs1, fc1) if literal else s.loads(t0)   # literal: θ F1 + (1 − θ) F1 = F1
    cap_rhs = b.capacity_printed if printed else b.capacity
    rhs_u = fs1 if th_u == 1 else -(1 - th_u) * (b.equilibrium @ y0) + th_u * fs1 + (1 - th_u) * fs0
    rhs_c = cap_rhs @ y0 - (1 - th_c) * dt * (b.diffusion @ y0) + dt * (th_c * fc1 + (1 - th_c) * fc0)
    build = lambda: sp.vstack([th_u * b.equilibrium, b.capacity + th_c * dt * b.diffusion])
    return solver.solve(("theta", th_u, th_c, dt), build, np.concatenate([rhs_u, rhs_c]),
                        s.fixed_values(t0 + dt), _rows(s, th_u, 1.0))


def _bdf2_step(s, b, solver, t1, dt, dt_prev, y0, y_prev):
    """Variable-step BDF2: ẏ ≈ (a0 y1 − a1 y0 + a2 y_prev)/dt with ω = dt/dt_prev."""
    w = dt / dt_prev
    a0, a1, a2 = (1 + 2 * w) / (1 + w), 1 + w, w**2 / (1 + w)
    fs1, fc1 = s.loads(t1)
    rhs_c = b.capacity @ (a1 * y0 - a2 * y_prev) + dt * fc1
    build = lambda: sp.vstack([b.equilibrium, a0 * b.capacity + dt * b.diffusion])
    return solver.solve(("bdf2", dt, w), build, np.concatenate([fs1, rhs_c]), s.fixed_values(t1),
                        _rows(s, 1.0, a0))
