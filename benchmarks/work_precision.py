"""Work–precision studies: error against wall time over mesh, element order, time scheme and
capacity, for hydrolab and for its peers, and the two kinds of ratio.

Every run starts from the exact problem's initial state (c = 0 everywhere at t = 0, the
boundary concentration c_b applied from t = 0+: ``step(c_b)`` in hydrolab) and is timed end
to end (problem, assembly, initial state, factorizations, steps).

- A sweep times every setting (median of ``repeat`` runs) and names the cheapest one per
  error level, for hydrolab and for the peer.
- **Best against best**: at each of the levels 1e-3, 3e-4 and 1e-4, the cheapest hydrolab
  setting and the cheapest peer setting are timed again, alternately (at least ``DUEL``
  rounds, and until each side has run ``DUEL_SECONDS``, at most ``DUEL_MAX``), and the
  ratio is that of the medians: what a user gains.
- **Same discretisation, same solver**: matched settings (same mesh, element, scheme, steps;
  SuperLU with a minimum-degree ordering in both) timed alternately; the two errors agree to
  round-off, which is checked: the code's own efficiency.

The rollers plate has a second peer, NGSolve (:mod:`ngsolve_peer`: Q1 or Q2, BE or BDF2,
PARDISO through NGSolve's binding), swept over the scikit-fem peer's settings serially, and
in its TaskManager on the ``--threads`` threads on the finest meshes; it is kept under
``"other_peers"`` with its own cheapest rows, duels and matched pairs (hydrolab with PARDISO
there).  Its error is hydrolab's quadrature of its c evaluated at hydrolab's nodes, so a
matched pair's errors agree to round-off.
"""
from __future__ import annotations

import importlib.metadata
import importlib.util
import itertools
import os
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
TARGET_1D = 2.0                       # hydrolab at least 2× the best peer in 1D (the baseline)
TARGET_2D = 1.5                       # ... and 1.5× the best of scikit-fem and of NGSolve in 2D
DUEL = 5                              # alternating rounds of a final comparison, at least ...
DUEL_SECONDS = 1.0                    # ... and until each side has run this long (s) ...
DUEL_MAX = 51                         # ... in at most this many rounds
REPEAT_BELOW = 0.3                    # s: a setting faster than this is timed ``repeat`` times


def median_time(fn, repeat=3):
    """(median wall time of ``repeat`` calls, last result)."""
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def interleaved(fns: dict, rounds: int = DUEL, seconds: float | None = None,
                most: int = DUEL_MAX) -> dict:
    """Median wall time of each of ``fns`` (name -> callable), the calls alternating: at
    least ``rounds`` rounds, more while a side has run less than ``seconds`` in all (a run of
    a few ms is timed about a hundred times: the median of five moved by 30 % between runs
    on a shared machine), at most ``most``; ``"rounds"`` says how many.  ``seconds``:
    ``DUEL_SECONDS`` by default (a quick run sets it to 0)."""
    seconds = DUEL_SECONDS if seconds is None else seconds
    times, done = {k: [] for k in fns}, 0
    while done < rounds or (done < most and min(sum(v) for v in times.values()) < seconds):
        for k, fn in fns.items():
            t0 = time.perf_counter()
            fn()
            times[k].append(time.perf_counter() - t0)
        done += 1
    return {**{k: statistics.median(v) for k, v in times.items()}, "rounds": done}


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


def _best_vs_best(ours, peer, runs, target):
    """The cheapest of each side at each target level, re-timed alternately; ``met``: the
    ratio peer / hydrolab is at least ``target``."""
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
                    "peer_time": t["peer"], "ratio": t["peer"] / t["ours"], "rounds": t["rounds"],
                    "target": target, "met": t["peer"] / t["ours"] >= target})
    return out


def _same(pairs):
    """Matched settings (label, ours, peer: runs as in :func:`_sweep`), timed alternately."""
    out = []
    for label, ours, peer in pairs:
        e_ours, e_peer = ours()(), peer()()
        t = interleaved({"ours": ours, "peer": peer})
        out.append({"setting": label, "ours_time": t["ours"], "peer_time": t["peer"],
                    "ratio": t["peer"] / t["ours"], "ours_error": e_ours, "peer_error": e_peer,
                    "rounds": t["rounds"]})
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
    repeat = 1 if quick else 5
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
                    rows, peer_rows, {**ours, **peer}, same, TARGET_1D)


def _peer_part(peer_what, rows, peer_rows, runs, same, target=TARGET_2D):
    """One peer's rows, cheapest rows, duels against hydrolab's ``rows`` and matched pairs."""
    return {"peer": peer_what, "peer_rows": peer_rows, "cheapest_peer": _cheapest(peer_rows),
            "best_vs_best": _best_vs_best(rows, peer_rows, runs, target) if peer_rows else [],
            "same": _same(same)}


def _summary(what, peer_what, rows, peer_rows, runs, same, target=TARGET_2D):
    return {"what": what, "rows": rows, "cheapest": _cheapest(rows),
            **_peer_part(peer_what, rows, peer_rows, runs, same, target)}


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


def ngsolve_ready() -> bool:
    """NGSolve and pip's ``mkl`` (where NGSolve finds PARDISO) are both installed."""
    try:
        importlib.metadata.version("mkl")
    except importlib.metadata.PackageNotFoundError:
        return False
    return importlib.util.find_spec("ngsolve") is not None


def _ngsolve_run(el, n, scheme, k, threads=None):
    """A run of the NGSolve peer (serial, or its TaskManager on ``threads``); its error is
    hydrolab's quadrature of its c at the nodes of hydrolab's mesh of the same space."""
    from ngsolve_peer import HYDROLAB_ELEMENT, Peer, threading

    def run():
        with threading(threads):
            peer = Peer(M, L, L, n, n, CB, el).run(T_TARGET, k, scheme)

        def error():
            p = _rollers_problem(HYDROLAB_ELEMENT[el], n)
            return l2_error(p, peer.c_at(p.mesh.nodes), _exact_c_2d) / l2_norm(p, _exact_c_2d)
        return error
    return run


def _rollers_settings(quick):
    steps = (10, 30, 100) if quick else (10, 30, 100, 300)
    sizes = {"q4": (4, 8) if quick else (4, 8, 16, 32, 64), "q9": (4, 8) if quick else (2, 4, 8, 16, 32)}
    return steps, {"q1": sizes["q4"], "q2": sizes["q9"]}, sizes


def _matched(quick, ours_solver, peer_run, solver_label):
    """(label, hydrolab run, peer run) of the matched settings of the rollers plate."""
    pairs = [("q4", "q1", n, "BE", "backward-euler", "be", k)
             for n, k in ((16, 30),) + (() if quick else ((64, 100),))]
    pairs += [("q9", "q2", n, "BDF2", "bdf2", "bdf2", k)
              for n, k in ((8, 30),) + (() if quick else ((32, 100),))]
    return [(f"{el}/{pel.upper()} {n}x{n} {label} steps={k} {solver_label}",
             _rollers_run(el, n, scheme, k, ours_solver), peer_run(pel, n, pscheme, k))
            for el, pel, n, label, scheme, pscheme, k in pairs]


def _skfem_part(quick, rows, ours, repeat):
    steps, peer_sizes, _ = _rollers_settings(quick)
    peer = {f"scikit-fem {el} {n}x{n} {scheme} steps={k}": _peer_run(el, n, scheme, k)
            for el in ("q1", "q2") for n in peer_sizes[el]
            for scheme, k in itertools.product(("be", "bdf2"), steps)}
    same = _matched(quick, "superlu", _peer_run, "SuperLU")
    return _peer_part("scikit-fem Q1 or Q2, BE or BDF2, SuperLU (user-guide options: symmetric "
                      "mode, MMD on AᵀA, equilibration)", rows, _sweep(peer, repeat),
                      {**ours, **peer}, same)


def _ngsolve_part(quick, rows, ours, repeat):
    """NGSolve serial on every mesh, and in its TaskManager on all threads on the finest of
    each element: on these meshes (at most 12,675 unknowns) the two are about even on an idle
    2-core machine (Q1 64x64 BDF2 300 steps: 0.98 s in the TaskManager, 1.02 s serial), and
    the TaskManager loses badly on a loaded one (5.9 against 2.6 s), so the coarser meshes
    are run serially only."""
    steps, peer_sizes, _ = _rollers_settings(quick)
    peer = {}
    all_threads = int(os.environ.get("OMP_NUM_THREADS") or os.cpu_count() or 1)   # --threads
    for el, scheme, k in itertools.product(("q1", "q2"), ("be", "bdf2"), steps):
        for n, threads in [(n, None) for n in peer_sizes[el]] + [(peer_sizes[el][-1], all_threads)]:
            label = "serial" if threads is None else f"taskmanager={threads}"
            peer[f"ngsolve {el} {n}x{n} {scheme} steps={k} {label}"] = _ngsolve_run(el, n, scheme,
                                                                                  k, threads)
    same = _matched(quick, "pardiso", _ngsolve_run, "PARDISO")
    return _peer_part("NGSolve Q1 or Q2, BE or BDF2, PARDISO through its binding (METIS, no "
                      "iterative refinement), serial or TaskManager; error by hydrolab's "
                      "quadrature", rows, _sweep(peer, repeat), {**ours, **peer}, same)


def rollers_2d(quick):
    """The rollers plate on a square (exact: the 1D series), against scikit-fem Q1/Q2 with
    BE or BDF2 and SuperLU (the solver that wins at these sizes), and against NGSolve."""
    steps, _, sizes = _rollers_settings(quick)
    repeat = 1 if quick else 5
    ours = {}
    for el in ("q4", "q9"):
        for n in sizes[el]:
            # the adaptive runs on the finest mesh cost 7-10 s each and are never the cheapest
            # at any level (their error is the time error of their tolerance): not run there
            adaptive = ("adaptive",) if quick or n != sizes[el][-1] else ()
            for scheme in ("backward-euler", "bdf2") + adaptive:
                for k in ((1e-2, 1e-3) if scheme == "adaptive" else steps):
                    key = "tol" if scheme == "adaptive" else "steps"
                    ours[f"{el} {n}x{n} {scheme} {key}={k}"] = _rollers_run(el, n, scheme, k)
    rows = _sweep(ours, repeat)
    what = ("2D rollers plate on a square, c_b from t = 0+; relative L2 error of c at "
            "t = 0.1 L²/D")
    out = ({"what": what, "rows": rows, "cheapest": _cheapest(rows),
            **_skfem_part(quick, rows, ours, repeat)} if importlib.util.find_spec("skfem") else
           _summary(what + " (scikit-fem not installed)", "", rows, [], ours, []))
    if ngsolve_ready():
        out["other_peers"] = {"ngsolve": _ngsolve_part(quick, rows, ours, repeat)}
    return out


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
