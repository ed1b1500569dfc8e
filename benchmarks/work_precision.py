"""Work–precision studies: error against wall time over mesh, element order, time scheme and
capacity, with the cheapest setting named per error level, and the peers' times."""
from __future__ import annotations

import itertools

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from hydrolab import Material
from hydrolab.fem.elements import get
from hydrolab.mesh import rectangle
from hydrolab.post import l2_error, l2_norm
from hydrolab.problem import Dirichlet, Problem, layer, rollers
from hydrolab.solve import integrate, integrate_adaptive
from hydrolab.verify import analytic, errors, plane_case

M = Material()
L, CB = 1e-3, 10.0
T_TARGET = 0.1 * L**2 / M.D           # the t = 0.1 L²/D
LEVELS = (1e-2, 1e-3, 3e-4, 1e-4, 1e-5)
TARGET_LEVEL = 3e-4


def _last(run):
    for t, s in run:
        pass
    return t, s


def _march(problem, scheme, steps, capacity):
    if scheme == "adaptive":
        return _last(integrate_adaptive(problem, T_TARGET, tol=steps, capacity=capacity))
    name, startup = ("crank-nicolson", 2) if scheme == "cn+2be" else (scheme, 0)
    return _last(integrate(problem, np.linspace(0, T_TARGET, steps + 1), name,
                           capacity=capacity, startup=startup))


def _exact_c(x):
    return analytic.concentration_load(np.ravel(x), [T_TARGET], M, L, CB)[0].reshape(np.shape(x))


def _cheapest(rows):
    out = []
    for level in LEVELS:
        ok = [r for r in rows if r["error"] <= level]
        if ok:
            best = min(ok, key=lambda r: r["time"])
            out.append({"level": level, **best})
    return out


def plain_layer(n_el, n_steps):
    """A plain 1D code: linear elements assembled element by element, backward Euler with
    fixed steps, SuperLU once (the kind of code the 3× target compares with)."""
    n = n_el + 1
    h = L / n_el
    mod, d, c0, crt = M.oedometric, M.D, M.c0, M.chi * M.RT
    A = sp.lil_matrix((2 * n, 2 * n))
    B = sp.lil_matrix((2 * n, 2 * n))
    dt = T_TARGET / n_steps
    for e in range(n_el):
        idx = [e, e + 1]
        k = np.array([[1, -1], [-1, 1]]) / h
        mm = h / 6 * np.array([[2, 1], [1, 2]])
        g = np.array([[-0.5, -0.5], [0.5, 0.5]])
        for a in range(2):
            for b in range(2):
                i, j = idx[a], idx[b]
                A[i, j] += mod * k[a, b]
                A[i, n + j] += crt * g[a, b]
                A[n + i, j] += c0 * g[b, a]
                A[n + i, n + j] += mm[a, b] + dt * d * k[a, b]
                B[n + i, j] += c0 * g[b, a]
                B[n + i, n + j] += mm[a, b]
    fixed = np.array([0, 2 * n - 1])
    free = np.setdiff1d(np.arange(2 * n), fixed)
    A, B = A.tocsr(), B.tocsr()
    lu = spla.splu(A[free][:, free].tocsc())
    y = np.zeros(2 * n)
    y[2 * n - 1] = CB
    y[:n] = 0.0
    for _ in range(n_steps):
        rhs = B @ y
        new = y.copy()
        new[free] = lu.solve(rhs[free] - A[free][:, fixed] @ y[fixed])
        y = new
    return y[n:]


def layer_1d(quick, best_of):
    """The 1D layer under a concentration load, error of c at t = 0.1 L²/D."""
    n_els = (8, 16, 32) if quick else (8, 16, 32, 64, 128)
    steps = (10, 30, 100) if quick else (10, 30, 100, 300, 1000)
    tols = (1e-2, 1e-3) if quick else (1e-2, 1e-3, 1e-4, 1e-5)
    rows = []
    for el, n, cap in itertools.product(("line2", "line3"), n_els, ("consistent", "lumped")):
        p = layer(M, L, n, el, c_b=CB)
        for scheme in ("backward-euler", "cn+2be", "bdf2", "adaptive"):
            for k in (tols if scheme == "adaptive" else steps):
                t, (tt, s) = best_of(lambda: _march(p, scheme, k, cap))
                err = l2_error(p, s.c, _exact_c) / l2_norm(p, _exact_c)
                rows.append({"setting": f"{el} n={n} {scheme} {'tol' if scheme == 'adaptive' else 'steps'}={k} {cap}",
                             "time": t, "error": err})
    peer = []
    x_exact = lambda n: _exact_c(np.linspace(0, L, n + 1))
    for n, k in itertools.product((32, 128) if quick else (16, 32, 64, 128, 256, 512),
                                  (300, 3000) if quick else (30, 100, 300, 1000, 3000, 10000)):
        t, c = best_of(lambda: plain_layer(n, k))
        p = layer(M, L, n, "line2", c_b=CB)                 # the plain code's mesh and element
        err = l2_error(p, c, _exact_c) / l2_norm(p, _exact_c)
        peer.append({"setting": f"plain line2 n={n} BE steps={k}", "time": t, "error": err})
    return _summary("1D layer, concentration load; relative L2 error of c at t = 0.1 L²/D",
                    rows, peer, "1D layer at error ≤ 3e-4: plain linear BE fixed-step code / hydrolab",
                    3.0)


def _summary(what, rows, peer, target_what, target_ratio):
    ours = [r for r in rows if r["error"] <= TARGET_LEVEL]
    theirs = [r for r in peer if r["error"] <= TARGET_LEVEL]
    targets = []
    if ours and theirs:
        a, b = min(r["time"] for r in ours), min(r["time"] for r in theirs)
        targets.append({"what": target_what, "ours": a, "peer": b, "ratio": b / a,
                        "met": b / a >= target_ratio})
    return {"what": what, "rows": rows, "peer_rows": peer, "cheapest": _cheapest(rows),
            "cheapest_peer": _cheapest(peer), "targets": targets}


def _rollers_problem(el, n):
    mesh = rectangle(L, L, n, n, el)
    return Problem(mesh, get(el), M, dirichlet=rollers("left", "right", "bottom")
                   + (Dirichlet("c", "top", CB),))


def _exact_c_2d(p):
    return _exact_c(p[:, 1])


def rollers_2d(quick, best_of):
    """The rollers plate on a square (exact: the 1D series), against scikit-fem Q4 + BE."""
    sizes = (4, 8) if quick else (4, 8, 16, 32)
    steps = (10, 30, 100) if quick else (10, 30, 100, 300)
    rows = []
    for el, n in itertools.product(("q4", "q9"), sizes):
        p = _rollers_problem(el, n)
        for scheme in ("backward-euler", "bdf2", "adaptive"):
            for k in ((1e-2, 1e-3) if scheme == "adaptive" else steps):
                t, (tt, s) = best_of(lambda: _march(p, scheme, k, "consistent"))
                err = l2_error(p, s.c, _exact_c_2d) / l2_norm(p, _exact_c_2d)
                rows.append({"setting": f"{el} {n}x{n} {scheme} {'tol' if scheme == 'adaptive' else 'steps'}={k}",
                             "time": t, "error": err})
    peer = []
    try:
        from skfem_peer import Peer
    except ImportError:
        return _summary("rollers plate (scikit-fem not installed)", rows, [], "", 3.0)
    for n, k in itertools.product((8, 16) if quick else (8, 16, 32, 64),
                                  (30, 100) if quick else (30, 100, 300, 1000)):
        def solve():
            peer_ = Peer(M, L, L, n, n, CB).assemble().factor(T_TARGET / k)
            y = peer_.initial()
            y[peer_.fixed] = peer_.values
            for _ in range(k):
                y = peer_.step(y)
            return peer_, y
        t, (peer_, y) = best_of(solve)
        p = _rollers_problem("q4", n)
        xy = peer_.mesh.p.T
        order = np.lexsort((xy[:, 0], xy[:, 1]))            # to hydrolab's node numbering
        ours_order = np.lexsort((p.mesh.nodes[:, 0], p.mesh.nodes[:, 1]))
        c = np.empty(p.mesh.n_nodes)
        c[ours_order] = peer_.c_nodal(y)[order]
        err = l2_error(p, c, _exact_c_2d) / l2_norm(p, _exact_c_2d)
        peer.append({"setting": f"scikit-fem q4 {n}x{n} BE steps={k}", "time": t, "error": err})
    return _summary("2D rollers plate on a square; relative L2 error of c at t = 0.1 L²/D",
                    rows, peer, "rollers plate at error ≤ 3e-4: scikit-fem Q4 + BE / hydrolab", 3.0)


def manufactured_2d(quick, best_of):
    """The manufactured solution: error of u and c against time (hydrolab only)."""
    rows = []
    for el, sizes in (("q4", (8, 16) if quick else (8, 16, 32)), ("q9", (4, 8) if quick else (4, 8, 16)),
                      ("t3", (8,) if quick else (8, 16, 32)), ("t6", (4,) if quick else (4, 8, 16))):
        for n in sizes:
            case = plane_case(el, n)
            for k in ((10, 40) if quick else (10, 40, 160)):
                t, e = best_of(lambda: errors(case, k, "bdf2"), 1)
                eu, ec = e["u"], e["c"]
                rows.append({"setting": f"{el} {n}x{n} bdf2 steps={k}", "time": t,
                             "error": max(eu, ec), "error_u": eu, "error_c": ec})
    return _summary("2D manufactured solution; max of the relative L2 errors of u and c at t_end",
                    rows, [], "", 3.0)
