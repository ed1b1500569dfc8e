"""A plain, vectorised 1D code for the layer under a concentration load: the peer of the 1D
benchmarks.

Linear elements for u and c, matrices assembled from all element matrices at once (COO),
Dirichlet conditions by condensation with the blocks sliced once, the step matrix factored
once by SuperLU (minimum-degree ordering on Aᵀ + A, as SuperLU's guide recommends for a
symmetric pattern), and a step loop that does one product and one solve.  Backward Euler or
constant-step BDF2 (first step backward Euler).  The exact problem's initial state: c = 0 at
t = 0 everywhere, c_b on the right from the first step on.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

LOCAL = {"k": np.array([[1.0, -1.0], [-1.0, 1.0]]),           # ∫ N_a' N_b' dx · h
         "m": np.array([[2.0, 1.0], [1.0, 2.0]]) / 6.0,       # ∫ N_a N_b dx / h
         "g": np.array([[-0.5, -0.5], [0.5, 0.5]])}           # ∫ N_a' N_b dx


def _global(n_el: int, local: np.ndarray, scale: float) -> sp.csr_matrix:
    """Σ_e scale·local over the chain of n_el elements, (n_el + 1, n_el + 1)."""
    e = np.arange(n_el)
    nodes = np.stack([e, e + 1], axis=1)                        # (n_el, 2)
    rows = np.repeat(nodes, 2, axis=1).ravel()
    cols = np.tile(nodes, (1, 2)).ravel()
    vals = np.tile(scale * local.ravel(), n_el)
    return sp.coo_matrix((vals, (rows, cols)), shape=(n_el + 1,) * 2).tocsr()


class Baseline:
    """The layer of length ``length`` (m), u = 0 at x = 0, c = c_b at x = L, ``n_el`` linear
    elements; ``material`` a :class:`hydrolab.Material` (its oedometric modulus, D, c0, χRT)."""

    def __init__(self, material, length: float, n_el: int, c_b: float):
        m, h = material, length / n_el
        n = n_el + 1
        self.K = _global(n_el, LOCAL["k"], m.oedometric / h)
        self.G = _global(n_el, LOCAL["g"], 1.0)
        self.X = _global(n_el, LOCAL["m"], h)
        self.Kc = _global(n_el, LOCAL["k"], m.D / h)
        self.crt, self.c0 = m.chi * m.RT, m.c0
        self.content = sp.hstack([m.c0 * self.G.T, self.X]).tocsr()   # ion content m(y), (n, 2n)
        self.fixed = np.array([0, 2 * n - 1])                       # u(0), c(L)
        self.free = np.setdiff1d(np.arange(2 * n), self.fixed)
        self.g = np.array([0.0, c_b])
        self.n = n

    def factor(self, dt: float, a: float = 1.0):
        """Factor [[K, χRT G], [a c0 Gᵀ, a X + Δt K_c]] on the free dofs (a = 1 BE, 3/2 BDF2)."""
        A = sp.bmat([[self.K, self.crt * self.G],
                     [a * self.c0 * self.G.T, a * self.X + dt * self.Kc]]).tocsr()[self.free]
        self.A_fd_g = A[:, self.fixed] @ self.g
        self.lu = spla.splu(A[:, self.free].tocsc(), permc_spec="MMD_AT_PLUS_A")
        self.rows_c = np.arange(self.n - 1, 2 * self.n - 2)        # free rows of c(x_0..x_{n-2})
        return self

    def _solve(self, content: np.ndarray) -> np.ndarray:
        b = -self.A_fd_g
        b[self.rows_c] += content[:-1]                              # c(L) is prescribed
        y = np.empty(2 * self.n)
        y[self.fixed] = self.g
        y[self.free] = self.lu.solve(b)
        return y

    def run(self, t_end: float, steps: int, scheme: str = "be") -> np.ndarray:
        """c (n,) at ``t_end`` (s) after ``steps`` constant steps from the exact initial state."""
        dt = t_end / steps
        y_prev, y = None, np.zeros(2 * self.n)
        self.factor(dt)
        y_prev, y = y, self._solve(self.content @ y)
        if scheme == "bdf2" and steps > 1:
            self.factor(dt, 1.5)
            for _ in range(steps - 1):
                y_prev, y = y, self._solve(self.content @ (2.0 * y - 0.5 * y_prev))
        else:
            for _ in range(steps - 1):
                y = self._solve(self.content @ y)
        return y[self.n:]
