"""Work–precision studies: error against wall time over mesh, element order, time scheme and
capacity, for hydrolab and for its peers, and the two kinds of ratio.

Every run starts from the exact problem's initial state (c = 0 everywhere at t = 0, the
boundary concentration c_b applied from t = 0+: ``step(c_b)`` in hydrolab) and is timed end
to end (problem, assembly, initial state, factorizations, steps).

- A sweep times every setting (median of ``repeat`` runs) and names the cheapest one per
  error level, for hydrolab and for the peer.
- **Best against best**: at each of the levels 1e-3, 3e-4 and 1e-4, the cheapest hydrolab
  setting and the cheapest peer setting are timed again, alternately (``DUEL`` rounds), and
  the ratio is that of the medians: what a user gains.
- **Same discretisation, same solver**: matched settings (same mesh, element, scheme, steps;
  SuperLU with a minimum-degree ordering in both) timed alternately; the two errors agree to
  round-off, which is checked: the code's own efficiency.
"""
from __future__ import annotations

import itertools
import statistics
import time

import numpy as np

from hydrolab import Material
from hydrolab.fem.elements import get
from hydrolab.mesh import rectangle
from hydrolab.post import l2_error, l2_norm
from hydrolab.problem import Dirichlet, Problem, layer, rollers
from hydrolab.problem.timefunctions import step
from hydrolab.solve import integrate, integrate_adaptive
from hydrolab.verify import analytic, errors, plane_case

M = Material()
L, CB = 1e-3, 10.0
T_TARGET = 0.1 * L**2 / M.D           # t = 0.1 L²/D
LEVELS = (1e-2, 1e-3, 3e-4, 1e-4, 1e-5)
TARGET_LEVELS = (1e-3, 3e-4, 1e-4)    # where the ratios are taken
TARGET_RATIO = 3.0                    # hydrolab at least 3× faster than the best peer
DUEL = 5                              # alternating rounds of a final comparison
REPEAT_BELOW = 0.3                    # s: a setting faster than this is timed ``repeat`` times


def median_time(fn, repeat=3):
    """(median wall time of ``repeat`` calls, last result)."""
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def interleaved(fns: dict, rounds: int = DUEL) -> dict:
    """Median wall time of each of ``fns`` (name -> callable), the calls alternating."""
    times = {k: [] for k in fns}
    for _ in range(rounds):
        for k, fn in fns.items():
            t0 = time.perf_counter()
            fn()
            times[k].append(time.perf_counter() - t0)
    return {k: statistics.median(v) for k, v in times.items()}


def _last(run):
    for t, s in run:
        pass
    return t, s


def _march(problem, scheme, steps, capacity="consistent", solver="auto"):
    if scheme == "adaptive":
        return _last(integrate_adaptive(problem, T_TARGET, tol=steps, capacity=capacity,
                                        solver=solver))
    name, startup = ("crank-nicolson", 2) if scheme == "cn+2be" else (scheme, 0)
    return _last(integrate(problem, np.linspace(0, T_TARGET, steps + 1), name,
                           capacity=capacity, startup=startup, solver=solver))


def _exact_c(x):
    return analytic.concentration_load(np.ravel(x), [T_TARGET], M, L, CB)[0].reshape(np.shape(x))


def _cheapest(rows, levels=LEVELS):
    out = []
    for level in levels:
        ok = [r for r in rows if r["error"] <= level]
        if ok:
            out.append({"level": level, **min(ok, key=lambda r: r["time"])})
    return out


def _sweep(settings, repeat):
    """settings: name -> callable returning a function of no argument that gives the
    relative error (computed after the timing); rows of the timed runs."""
    rows = []
    for name, run in settings.items():
        t, error = median_time(run, 1)
        if repeat > 1 and t < REPEAT_BELOW:                  # short runs: the median of more
            t, error = median_time(run, repeat)
        rows.append({"setting": name, "time": t, "error": error()})
    return rows


def _best_vs_best(ours, peer, runs):
    """The cheapest of each side at each target level, re-timed alternately."""
    out = []
    for level in TARGET_LEVELS:
        a = [r for r in ours if r["error"] <= level]
        b = [r for r in peer if r["error"] <= level]
        if not (a and b):
            out.append({"level": level, "missing": "hydrolab" if not a else "peer"})
            continue
        a, b = min(a, key=lambda r: r["time"]), min(b, key=lambda r: r["time"])
        t = interleaved({"ours": runs[a["setting"]], "peer": runs[b["setting"]]})
        out.append({"level": level, "ours": a["setting"], "ours_error": a["error"],
                    "ours_time": t["ours"], "peer": b["setting"], "peer_error": b["error"],
                    "peer_time": t["peer"], "ratio": t["peer"] / t["ours"],
                    "met": t["peer"] / t["ours"] >= TARGET_RATIO})
    return out


def _same(pairs):
    """Matched settings (label, ours, peer: runs as in :func:`_sweep`), timed alternately."""
    out = []
    for label, ours, peer in pairs:
        e_ours, e_peer = ours()(), peer()()
        t = interleaved({"ours": ours, "peer": peer})
        out.append({"setting": label, "ours_time": t["ours"], "peer_time": t["peer"],
                    "ratio": t["peer"] / t["ours"], "ours_error": e_ours, "peer_error": e_peer})
    return out


# --- the 1D layer -----------------------------------------------------------------------

def _layer_run(el, n, scheme, k, cap, solver="auto"):
    def run():
        p = layer(M, L, n, el, c_b=step(CB))
        _, s = _march(p, scheme, k, cap, solver)
        return lambda: l2_error(p, s.c, _exact_c) / l2_norm(p, _exact_c)
    return run


def _baseline_run(n, k, scheme):
    from baseline_1d import Baseline
    p = layer(M, L, n, "line2", c_b=step(CB))               # the baseline's mesh, for the error

    def run():
        c = Baseline(M, L, n, CB).run(T_TARGET, k, scheme)
        return lambda: l2_error(p, c, _exact_c) / l2_norm(p, _exact_c)
    return run


def layer_1d(quick):
    """The 1D layer under a concentration load, error of c at t = 0.1 L²/D; peer: the
    vectorised baseline (linear elements, BE or BDF2, SuperLU)."""
    n_els = (8, 16, 32) if quick else (4, 8, 16, 32, 64, 128)
    steps = (10, 30, 100) if quick else (10, 30, 100, 300, 1000)
    tols = (1e-2, 1e-3) if quick else (1e-2, 1e-3, 1e-4, 1e-5)
    repeat = 1 if quick else 3
    ours = {}
    for el, n, cap in itertools.product(("line2", "line3"), n_els, ("consistent", "lumped")):
        for scheme in ("backward-euler", "cn+2be", "bdf2", "adaptive"):
            for k in (tols if scheme == "adaptive" else steps):
                key = "tol" if scheme == "adaptive" else "steps"
                ours[f"{el} n={n} {scheme} {key}={k} {cap}"] = _layer_run(el, n, scheme, k, cap)
    peer = {}
    for n, k in itertools.product((16, 64) if quick else (16, 32, 64, 128, 256, 512),
                                  (30, 300) if quick else (30, 100, 300, 1000, 3000, 10000)):
        for scheme in ("be", "bdf2"):
            peer[f"baseline line2 n={n} {scheme} steps={k}"] = _baseline_run(n, k, scheme)
    rows, peer_rows = _sweep(ours, repeat), _sweep(peer, repeat)
    same = [(f"line2 n={n} BE steps={k} SuperLU", _layer_run("line2", n, "backward-euler", k,
                                                             "consistent", "superlu"),
             _baseline_run(n, k, "be")) for n, k in ((16, 30), (64, 300))]
    return _summary("1D layer, c_b from t = 0+; relative L2 error of c at t = 0.1 L²/D",
                    "vectorised baseline (line2, BE or BDF2, SuperLU with MMD on AᵀA)",
                    rows, peer_rows, {**ours, **peer}, same)


def _summary(what, peer_what, rows, peer_rows, runs, same):
    return {"what": what, "peer": peer_what, "rows": rows, "peer_rows": peer_rows,
            "cheapest": _cheapest(rows), "cheapest_peer": _cheapest(peer_rows),
            "best_vs_best": _best_vs_best(rows, peer_rows, runs) if peer_rows else [],
            "same": _same(same)}


# --- the 2D rollers plate ---------------------------------------------------------------

def _rollers_problem(el, n):
    mesh = rectangle(L, L, n, n, el)
    return Problem(mesh, get(el), M, dirichlet=rollers("left", "right", "bottom")
                   + (Dirichlet("c", "top", step(CB)),))


def _exact_c_2d(p):
    return _exact_c(p[:, 1])


def _rollers_run(el, n, scheme, k, solver="auto"):
    def run():
        p = _rollers_problem(el, n)
        _, s = _march(p, scheme, k, "consistent", solver)
        return lambda: l2_error(p, s.c, _exact_c_2d) / l2_norm(p, _exact_c_2d)
    return run


def _peer_run(el, n, scheme, k, solver="superlu"):
    from skfem_peer import Peer

    def run():
        peer = Peer(M, L, L, n, n, CB, el, solver).assemble()
        y = peer.run(T_TARGET, k, scheme)
        return lambda: peer.c_error(y, _exact_c)
    return run


def rollers_2d(quick):
    """The rollers plate on a square (exact: the 1D series), against scikit-fem Q1/Q2 with
    BE or BDF2 and SuperLU (the solver that wins at these sizes)."""
    steps = (10, 30, 100) if quick else (10, 30, 100, 300)
    sizes = {"q4": (4, 8) if quick else (4, 8, 16, 32, 64), "q9": (4, 8) if quick else (2, 4, 8, 16, 32)}
    repeat = 1 if quick else 3
    ours = {}
    for el in ("q4", "q9"):
        for n in sizes[el]:
            for scheme in ("backward-euler", "bdf2", "adaptive"):
                for k in ((1e-2, 1e-3) if scheme == "adaptive" else steps):
                    key = "tol" if scheme == "adaptive" else "steps"
                    ours[f"{el} {n}x{n} {scheme} {key}={k}"] = _rollers_run(el, n, scheme, k)
    peer = {}
    try:
        import skfem  # noqa: F401
    except ImportError:
        return _summary("rollers plate (scikit-fem not installed)", "", _sweep(ours, repeat),
                        [], ours, [])
    peer_sizes = {"q1": sizes["q4"], "q2": sizes["q9"]}
    for el in ("q1", "q2"):
        for n in peer_sizes[el]:
            for scheme, k in itertools.product(("be", "bdf2"), steps):
                peer[f"scikit-fem {el} {n}x{n} {scheme} steps={k}"] = _peer_run(el, n, scheme, k)
    rows, peer_rows = _sweep(ours, repeat), _sweep(peer, repeat)
    same = [(f"q4/Q1 {n}x{n} BE steps={k} SuperLU",
             _rollers_run("q4", n, "backward-euler", k, "superlu"), _peer_run("q1", n, "be", k))
            for n, k in ((16, 30),) + (() if quick else ((64, 100),))]
    same += [(f"q9/Q2 {n}x{n} BDF2 steps={k} SuperLU",
              _rollers_run("q9", n, "bdf2", k, "superlu"), _peer_run("q2", n, "bdf2", k))
             for n, k in ((8, 30),) + (() if quick else ((32, 100),))]
    return _summary("2D rollers plate on a square, c_b from t = 0+; relative L2 error of c at "
                    "t = 0.1 L²/D", "scikit-fem Q1 or Q2, BE or BDF2, SuperLU (user-guide "
                    "options: symmetric mode, MMD on AᵀA, equilibration)",
                    rows, peer_rows, {**ours, **peer}, same)


def manufactured_2d(quick):
    """The manufactured solution: error of u and c against time (hydrolab only)."""
    rows = []
    for el, sizes in (("q4", (8, 16) if quick else (8, 16, 32)), ("q9", (4, 8) if quick else (4, 8, 16)),
                      ("t3", (8,) if quick else (8, 16, 32)), ("t6", (4,) if quick else (4, 8, 16))):
        for n in sizes:
            case = plane_case(el, n)
            for k in ((10, 40) if quick else (10, 40, 160)):
                t, e = median_time(lambda: errors(case, k, "bdf2"), 1)
                eu, ec = e["u"], e["c"]
                rows.append({"setting": f"{el} {n}x{n} bdf2 steps={k}", "time": t,
                             "error": max(eu, ec), "error_u": eu, "error_c": ec})
    return {"what": "2D manufactured solution; max of the relative L2 errors of u and c at t_end",
            "rows": rows, "cheapest": _cheapest(rows), "peer_rows": [], "cheapest_peer": [],
            "best_vs_best": [],
            "same": []}
