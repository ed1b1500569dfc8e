"""Scaling of the 2D coupled system (rollers plate, Q4, c_b from t = 0+): phase times, one
step against the memory-bandwidth bound, end-to-end times and peak memory from about 1e3 to
1e6 unknowns, each run in its own process, hydrolab and its peers interleaved.

Per size, the runs alternate hydrolab (BE), the scikit-fem peer with the same solver as
hydrolab (the one hydrolab chooses, through the same call: qdldl below 120,000 matrix
entries, about 4,600 unknowns here, PARDISO above), the scikit-fem peer with SuperLU
configured as its guide recommends, and the NGSolve peer (:mod:`ngsolve_peer`: Q1, BE,
PARDISO through NGSolve's binding) serial and with
its TaskManager on ``--threads`` threads, ``rounds`` times; each figure is the median over the
rounds.  End to end means from the mesh to the last of 101 steps, the initial state and every
factorization included.  BDF2 is run once at the largest size, for its peak memory (its
start-up factor is released).  NGSolve's ratio is taken at its best threading per size (the
lower median end to end), against hydrolab's solver of that size (PARDISO from 120,000
matrix entries, qdldl below).
"""
from __future__ import annotations

import json
import os
import resource
import statistics
import subprocess
import sys
import time

import numpy as np

from hydrolab import Material
from hydrolab.fem.elements import get
from hydrolab.mesh import rectangle
from hydrolab.problem import Dirichlet, Problem, assemble_system, rollers
from hydrolab.problem.timefunctions import step
from hydrolab.solve import initial_state
from hydrolab.solve.stepping import BACKWARD_EULER, BDF2, Operators
from work_precision import ngsolve_ready

M = Material()
L, CB, DT, STEPS = 1e-3, 10.0, 10.0, 100
NGSOLVE = ("ngsolve_serial", "ngsolve_threads")
KINDS = ("hydrolab", "peer_same", "peer_superlu", "hydrolab_bdf2") + NGSOLVE
#: NGSolve / hydrolab end to end, NGSolve at its best threading: at least this at about
#: this many unknowns
NGSOLVE_TARGETS = {10_000: 1.3, 100_000: 1.3, 1_000_000: 1.2}


def _grid(n_unknowns: int) -> int:
    """Cells per side of a square Q4 mesh with about n_unknowns = 3 (n + 1)² unknowns."""
    return max(2, int(round(np.sqrt(n_unknowns / 3))) - 1)


def _peak_mib() -> float:
    """Peak resident memory of this process (VmHWM; ru_maxrss would carry the parent's peak
    across fork and exec)."""
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def one(what: str, n_unknowns: int) -> dict:
    """Phase times (s) and peak RSS for one size and one code, in this process."""
    n = _grid(n_unknowns)
    if what == "hydrolab":
        return _ours(n, BACKWARD_EULER)
    if what == "hydrolab_bdf2":
        return _ours(n, BDF2())
    if what in NGSOLVE:
        return _ngsolve(n, None if what == "ngsolve_serial" else _threads())
    return _peer(n, what.split("_")[1])


def _threads() -> int:
    """The benchmark's thread count, as bench.py put it in the environment."""
    return int(os.environ.get("OMP_NUM_THREADS") or os.cpu_count() or 1)


def _ours(n, scheme):
    t0 = time.perf_counter()
    p = Problem(rectangle(L, L, n, n, "q4"), get("q4"), M,
                dirichlet=rollers("left", "right", "bottom") + (Dirichlet("c", "top", step(CB)),))
    t1 = time.perf_counter()
    s = assemble_system(p)
    ops = Operators(s, "auto")                                # row blocks and their solver
    t2 = time.perf_counter()
    past = [(0.0, initial_state(s).y)]
    t3 = time.perf_counter()
    past.append((DT, scheme.step(ops, past, DT, 1)))          # factorization + first step
    t4 = time.perf_counter()
    steps = []
    for k in range(2, STEPS + 2):
        ts = time.perf_counter()
        past = (past + [(k * DT, scheme.step(ops, past, k * DT, k))])[-2:]
        steps.append(time.perf_counter() - ts)
    t5 = time.perf_counter()
    fact = ops.linear.factors[-1]
    return {"unknowns": int(past[-1][1].size), "cells": n * n, "setup": t1 - t0,
            "assembly": t2 - t1, "initial_state": t3 - t2,
            "factorization": (t4 - t3) - statistics.median(steps),
            "one_step": statistics.median(steps), "steps_100": sum(steps[:STEPS]),
            "end_to_end": t5 - t0, "nnz_factors": int(fact.nnz_factors), "solver": fact.kind,
            "peak_rss_MiB": _peak_mib()}


def _peer(n, solver):
    from skfem_peer import Peer
    t0 = time.perf_counter()
    peer = Peer(M, L, L, n, n, CB, "q1", solver)
    t1 = time.perf_counter()
    peer.assemble()
    t2 = time.perf_counter()
    peer.factor(DT)
    t3 = time.perf_counter()
    y = peer.step_be(peer.initial())
    t4 = time.perf_counter()
    steps = []
    for _ in range(STEPS):
        ts = time.perf_counter()
        y = peer.step_be(y)
        steps.append(time.perf_counter() - ts)
    t5 = time.perf_counter()
    return {"unknowns": int(y.size), "cells": n * n, "setup": t1 - t0, "assembly": t2 - t1,
            "initial_state": 0.0, "factorization": t3 - t2,
            "one_step": statistics.median(steps), "steps_100": sum(steps),
            "end_to_end": t5 - t0, "nnz_factors": int(peer.lu.nnz_factors),
            "solver": getattr(peer.lu, "kind", solver), "peak_rss_MiB": _peak_mib()}


def _ngsolve(n, threads):
    """The NGSolve peer's phases: serial (``threads`` None) or in a TaskManager."""
    from ngsolve_peer import Peer, threading
    t0 = time.perf_counter()
    with threading(threads):
        peer = Peer(M, L, L, n, n, CB, "q1")
        t1 = time.perf_counter()
        peer.assemble(DT)
        t2 = time.perf_counter()
        peer.initial()
        t3 = time.perf_counter()
        peer.factor()
        t4 = time.perf_counter()
        peer.step_be()
        steps = []
        for _ in range(STEPS):
            ts = time.perf_counter()
            peer.step_be()
            steps.append(time.perf_counter() - ts)
        t5 = time.perf_counter()
    return {"unknowns": peer.n_unknowns, "cells": n * n, "setup": t1 - t0, "assembly": t2 - t1,
            "initial_state": t3 - t2, "factorization": t4 - t3,
            "one_step": statistics.median(steps), "steps_100": sum(steps), "end_to_end": t5 - t0,
            "nnz_factors": peer.nnz_factors, "solver": peer.solver,
            "threading": "serial" if threads is None else f"TaskManager, {threads} threads",
            "peak_rss_MiB": _peak_mib()}


def _child(bench_file, what, n, env, timeout):
    threads = ["--threads", env["OMP_NUM_THREADS"]] if env.get("OMP_NUM_THREADS") else []
    try:
        out = subprocess.run([sys.executable, bench_file, "--one", what, str(n)] + threads, env=env,
                             capture_output=True, text=True, timeout=timeout, check=True)
        return json.loads(out.stdout.strip().splitlines()[-1])
    except (subprocess.SubprocessError, json.JSONDecodeError, IndexError) as err:
        return {"unknowns": n, "failed": f"{type(err).__name__}: {str(err)[-300:]}"}


def _median_run(runs: list) -> dict:
    """Each figure the median over the rounds (the failed rounds left out)."""
    good = [r for r in runs if "failed" not in r]
    if not good:
        return runs[0]
    out = dict(good[0])
    for key, value in good[0].items():
        if isinstance(value, float):
            out[key] = statistics.median(r[key] for r in good)
    out["rounds"] = len(good)
    return out


def _exponent(rows, key):
    good = [r for r in rows if "failed" not in r and r["unknowns"] >= 5000]
    if len(good) < 2:
        return float("nan")
    return float(np.polyfit(np.log([r["unknowns"] for r in good]),
                            np.log([max(r[key], 1e-9) for r in good]), 1)[0])


def plan(quick: bool) -> list[tuple[int, dict]]:
    """(unknowns, {code: rounds}) per size: one size a decade, three rounds up to 1e5
    unknowns, two at 1e6 (hydrolab and the scikit-fem peer with the same solver: 52 s a run
    on 2 cores).  SuperLU's peer runs up to 1e5 unknowns (at 1e6 its factorization alone
    would take minutes and over 10 GiB); BDF2 runs once, at the largest size, for its
    memory; NGSolve (when installed) runs at every size, three rounds per threading up to
    1e5, and at 1e6 (52 s a run in its TaskManager, 73 s serial on 2 cores) two rounds in
    its TaskManager and one serial, the slower threading there.  The scaling study takes
    about 10 minutes in all: the budget of ``make bench`` (20 minutes) leaves no room for a
    size between 1e5 and 1e6."""
    ngs = NGSOLVE if ngsolve_ready() else ()
    if quick:
        return [(n, dict.fromkeys(KINDS[:4] + ngs, 1)) for n in (1_000, 10_000)]
    big = {"ngsolve_serial": 1, "ngsolve_threads": 2} if ngs else {}
    three = {"hydrolab": 3, "peer_same": 3, "peer_superlu": 3, **dict.fromkeys(ngs, 3)}
    return [(1_000, three), (10_000, three), (100_000, three),
            (1_000_000, {"hydrolab": 2, "peer_same": 2, "hydrolab_bdf2": 1, **big})]


def study(quick: bool, machine: dict, bench_file: str, env: dict) -> dict:
    """Rows per code, ratios and targets (see the module docstring)."""
    bandwidth = machine["read_GBps"] * 1e9
    table = {k: [] for k in KINDS}
    for n, codes in plan(quick):
        runs = {k: [] for k in codes}
        for r in range(max(codes.values())):                 # the codes alternate
            for k in codes:
                if r < codes[k]:
                    runs[k].append(_child(bench_file, k, n, env, 1800))
        for k in codes:
            row = _median_run(runs[k])
            if "failed" not in row and row["nnz_factors"]:
                row["bound"] = 2 * 8 * row["nnz_factors"] / bandwidth   # factor read twice
                row["step_over_bound"] = row["one_step"] / row["bound"]
            table[k].append(row)
    return {"rows": table, "ratios": _ratios(table),
            "exponents": {k: _exponent(table["hydrolab"], k) for k in
                          ("assembly", "factorization", "one_step", "end_to_end", "peak_rss_MiB")},
            "targets": _targets(table)}


def _match(rows, n):
    return next((r for r in rows if r.get("unknowns") == n and "failed" not in r), None)


def _best_ngsolve(table, n):
    """NGSolve's row of ``n`` unknowns at its best threading (lower end to end), or None."""
    rows = [r for k in NGSOLVE if (r := _match(table.get(k, []), n))]
    return min(rows, key=lambda r: r["end_to_end"], default=None)


def _ratios(table):
    """Per size: the scikit-fem peer's end-to-end time and assembly time per element over
    hydrolab's, with the same solver and with SuperLU; NGSolve's end to end over hydrolab's,
    per threading and at its best."""
    out = []
    for ours in table["hydrolab"]:
        if "failed" in ours:
            continue
        row = {"unknowns": ours["unknowns"], "hydrolab_solver": ours["solver"]}
        for k in ("peer_same", "peer_superlu"):
            peer = _match(table[k], ours["unknowns"])
            if peer:
                row[f"{k}_end_to_end"] = peer["end_to_end"] / ours["end_to_end"]
                row[f"{k}_assembly"] = peer["assembly"] / ours["assembly"]
                row[f"{k}_step"] = peer["one_step"] / ours["one_step"]
        for k in NGSOLVE:
            if peer := _match(table.get(k, []), ours["unknowns"]):
                row[f"{k}_end_to_end"] = peer["end_to_end"] / ours["end_to_end"]
        if best := _best_ngsolve(table, ours["unknowns"]):
            row["ngsolve_best"] = best["threading"]
            row["ngsolve_best_end_to_end"] = best["end_to_end"] / ours["end_to_end"]
        out.append(row)
    return out


def _targets(table):
    ours = [r for r in table["hydrolab"] if "failed" not in r]
    bdf2 = [r for r in table["hydrolab_bdf2"] if "failed" not in r]
    peer = [r for r in table["peer_same"] if "failed" not in r]
    out = []
    if not ours:
        return out
    big = ours[-1]
    out.append({"key": "step_over_bound", "unknowns": big["unknowns"],
                "what": f"one step / corrected bound (factor read twice) at {big['unknowns']} "
                        "unknowns (≤ 1.5)", "value": big["step_over_bound"],
                "met": big["step_over_bound"] <= 1.5})
    for name, rows in (("BE", ours), ("BDF2", bdf2)):
        if rows:
            gib = rows[-1]["peak_rss_MiB"] / 1024
            out.append({"what": f"peak memory with {name} at {rows[-1]['unknowns']} unknowns, "
                                "GiB (≤ 3.5)", "value": gib, "met": gib <= 3.5})
    match = [p for p in peer if p["unknowns"] == big["unknowns"]]
    if match:
        v = big["end_to_end"] / match[0]["end_to_end"]
        out.append({"what": f"hydrolab / peer end to end, same solver ({big['solver']}), 101 steps at "
                            f"{big['unknowns']} unknowns (≤ 0.5)", "value": v, "met": v <= 0.5})
    return out + _ngsolve_targets(table, ours, bdf2)


def _ngsolve_targets(table, ours, bdf2):
    """NGSolve at its best threading over hydrolab, end to end at about 1e4, 1e5 and 1e6
    unknowns (the sizes measured); hydrolab's peak memory over NGSolve's at the largest."""
    out = []
    for size, least in NGSOLVE_TARGETS.items():
        near = [r for r in ours if abs(np.log(r["unknowns"] / size)) < np.log(1.5)]
        best = near and _best_ngsolve(table, near[0]["unknowns"])
        if best:
            o, v = near[0], best["end_to_end"] / near[0]["end_to_end"]
            out.append({"key": f"ngsolve_end_to_end_{size}", "unknowns": o["unknowns"],
                        "what": f"NGSolve / hydrolab end to end, 101 steps at {o['unknowns']} "
                                f"unknowns (NGSolve {best['solver']}, {best['threading']}; "
                                f"hydrolab {o['solver']}) (≥ {least})",
                        "value": v, "met": v >= least})
    big = ours[-1]
    peaks = [r["peak_rss_MiB"] for k in NGSOLVE if (r := _match(table.get(k, []), big["unknowns"]))]
    for name, r in (("BE", big), ("BDF2", _match(bdf2, big["unknowns"]))):
        if peaks and r:
            v = r["peak_rss_MiB"] / min(peaks)
            out.append({"key": f"ngsolve_memory_{name}", "unknowns": big["unknowns"],
                        "what": f"NGSolve: hydrolab's peak memory with {name} / NGSolve's (BE, the "
                                f"lower of its threadings) at {big['unknowns']} unknowns (≤ 1)",
                        "value": v, "met": v <= 1.0})
    return out
