"""Scaling of the 2D coupled system: setup, assembly, factorization, one step, 100 steps and
peak memory from about 1e3 to 1e6 unknowns, each size in its own process; scikit-fem with
SuperLU as the peer."""
from __future__ import annotations

import json
import resource
import subprocess
import sys
import time

import numpy as np

from hydrolab import Material
from hydrolab.fem.elements import get
from hydrolab.mesh import rectangle
from hydrolab.problem import Dirichlet, Problem, assemble_system, rollers
from hydrolab.solve import initial_state
from hydrolab.solve.dirichlet import DirichletSolver
from hydrolab.solve.stepping import BACKWARD_EULER, Operators

M = Material()
L, CB, DT = 1e-3, 10.0, 10.0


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


def one(what: str, n_unknowns: int, solver: str) -> dict:
    """Phase times (s) and peak RSS for one size, in this process."""
    return (_ours if what == "hydrolab" else _peer)(_grid(n_unknowns), solver)


def _ours(n, solver):
    t0 = time.perf_counter()
    p = Problem(rectangle(L, L, n, n, "q4"), get("q4"), M,
                dirichlet=rollers("left", "right", "bottom") + (Dirichlet("c", "top", CB),))
    t1 = time.perf_counter()
    s = assemble_system(p)
    t2 = time.perf_counter()
    ops = Operators(s, solver)                                # row blocks and their DirichletSolver
    lin: DirichletSolver = ops.linear
    y = initial_state(s).y
    t3 = time.perf_counter()
    y = BACKWARD_EULER.step(ops, [(0.0, y)], DT, 1)           # factorization + one step
    t4 = time.perf_counter()
    y = BACKWARD_EULER.step(ops, [(DT, y)], 2 * DT, 2)
    t5 = time.perf_counter()
    for k in range(100):
        y = BACKWARD_EULER.step(ops, [((k + 2) * DT, y)], (k + 3) * DT, k + 3)
    t6 = time.perf_counter()
    fact = lin.factors[0]
    return {"unknowns": int(y.size), "cells": n * n, "setup": t1 - t0, "assembly": t2 - t1,
            "factorization": (t4 - t3) - (t5 - t4), "one_step": t5 - t4, "steps_100": t6 - t5,
            "nnz_factors": int(fact.nnz_factors), "solver": fact.kind, "peak_rss_MiB": _peak_mib()}


def _peer(n, _solver):
    from skfem_peer import Peer
    t0 = time.perf_counter()
    peer = Peer(M, L, L, n, n, CB)
    t1 = time.perf_counter()
    peer.assemble()
    t2 = time.perf_counter()
    peer.factor(DT)
    t3 = time.perf_counter()
    y = peer.initial()
    y[peer.fixed] = peer.values
    t4 = time.perf_counter()
    y = peer.step(y)
    t5 = time.perf_counter()
    for _ in range(100):
        y = peer.step(y)
    t6 = time.perf_counter()
    return {"unknowns": int(y.size), "cells": n * n, "setup": t1 - t0, "assembly": t2 - t1,
            "factorization": t3 - t2, "one_step": t5 - t4, "steps_100": t6 - t5,
            "nnz_factors": int(peer.lu.L.nnz + peer.lu.U.nnz), "solver": "superlu (defaults)",
            "peak_rss_MiB": _peak_mib()}


def _child(bench_file, what, n, solver, timeout):
    try:
        out = subprocess.run([sys.executable, bench_file, "--one", what, str(n), solver],
                             capture_output=True, text=True, timeout=timeout, check=True)
        return json.loads(out.stdout.strip().splitlines()[-1])
    except (subprocess.SubprocessError, json.JSONDecodeError, IndexError) as err:
        return {"unknowns": n, "failed": f"{type(err).__name__}: {str(err)[-300:]}"}


def _exponent(rows, key):
    good = [r for r in rows if "failed" not in r and r["unknowns"] >= 5000]
    if len(good) < 2:
        return float("nan")
    return float(np.polyfit(np.log([r["unknowns"] for r in good]),
                            np.log([max(r[key], 1e-9) for r in good]), 1)[0])


def study(quick: bool, machine: dict, bench_file: str) -> dict:
    sizes = (1_000, 10_000) if quick else (1_000, 10_000, 100_000, 400_000, 1_000_000)
    peer_sizes = sizes if quick else sizes
    bandwidth = machine["bandwidth_GBps"] * 1e9
    rows = []
    for n in sizes:
        r = _child(bench_file, "hydrolab", n, "auto", 900)
        if "failed" not in r:
            r["step_over_bound"] = r["one_step"] / (8 * r["nnz_factors"] / bandwidth)
        rows.append(r)
    peer = []
    try:
        import skfem  # noqa: F401
        for n in peer_sizes:
            r = _child(bench_file, "skfem", n, "superlu", 900)
            ours = next((o for o in rows if o["unknowns"] == r.get("unknowns") and "failed" not in o), None)
            if "failed" not in r and ours:
                r["assembly_ratio"] = (r["assembly"] / r["cells"]) / (ours["assembly"] / ours["cells"])
                total = lambda x: x["setup"] + x["assembly"] + x["factorization"] + x["one_step"] + x["steps_100"]
                r["total_ratio"] = total(r) / total(ours)
            peer.append(r)
    except ImportError:
        pass
    ok = [r for r in rows if "failed" not in r]
    exps = {k: _exponent(rows, k) for k in ("setup", "assembly", "factorization", "one_step",
                                            "steps_100", "peak_rss_MiB")}
    targets = []
    if ok:
        big = ok[-1]
        targets.append({"what": f"one step / factor-read bound at {big['unknowns']} unknowns (≤ 2)",
                        "value": big["step_over_bound"], "met": big["step_over_bound"] <= 2})
        targets.append({"what": f"peak memory at {big['unknowns']} unknowns, GiB (< 4)",
                        "value": big["peak_rss_MiB"] / 1024, "met": big["peak_rss_MiB"] < 4096})
    good_peer = [r for r in peer if "assembly_ratio" in r]
    if good_peer:
        r = good_peer[-1]
        targets.append({"what": f"assembly speed per element vs scikit-fem at {r['unknowns']} (≥ 5)",
                        "value": r["assembly_ratio"], "met": r["assembly_ratio"] >= 5})
        targets.append({"what": f"scikit-fem + SuperLU / hydrolab, total of setup, assembly, "
                                f"factorization and 101 steps at {r['unknowns']} (≥ 3)",
                        "value": r["total_ratio"], "met": r["total_ratio"] >= 3})
    return {"rows": rows, "peer": peer, "exponents": exps, "targets": targets}
