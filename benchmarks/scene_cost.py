"""hydrolab against its scikit-fem and NGSolve peers on the shipped scenes' own grids, end to end.

Two runs, each the gallery scene with its own kind of grid:

* Mandel's problem (``scenes/gallery_mandel.toml``) on 80 × 16 Q4 cells, 457 geometric BDF2
  steps (as ``factor_reuse.mandel``);
* Cryer's sphere (``scenes/gallery_cryer.toml``) with n = 16 (256 Q4 cells), on the scene's
  own time grid (60 geometric BDF2 steps).

Every step of a geometric grid has its own size, so every step factors a new matrix.
Timed end to end: hydrolab from the scene's data (validation, mesh, problem and its
checks, assembly, the undrained start, every factorization and step: ``Scene(data)`` and
``integrate(problem, times, "bdf2")`` with the scene's options); the peers
(:mod:`scene_peer`) from the mesh arrays (mesh, spaces, assembly, elimination, the
undrained start, every factorization and step): scikit-fem with SciPy's SuperLU as its
guide recommends for a symmetric pattern ("peer superlu") and with hydrolab's own solver
choice ("peer same"), and, where NGSolve is installed, NGSolve with PARDISO
("peer ngsolve").  The codes alternate within each of ``--repeat`` rounds (the order
rotating); medians are reported, with the ratio peer time / hydrolab time (target ≥ 2)
and the agreement of the histories (the centre concentration, Mandel's plate settlement:
the largest gap over the run relative to the largest value of hydrolab's history).

One thread per code by default (``--threads``, set for OpenMP, MKL and OpenBLAS before NumPy
loads).  Writes ``scene_cost.md`` and ``scene_cost.json`` (``--quick``: small grids, one
round, ``scene_cost_quick.*``) in ``--out`` (default ``benchmarks/results``).  Run:

    .venv/bin/python benchmarks/scene_cost.py [--repeat 3] [--quick] [--threads 1] [--out DIR]
"""
from __future__ import annotations

import os
import sys


sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from threads import THREAD_VARS, count, pin                    # noqa: E402

if __name__ == "__main__":                     # before NumPy loads its thread pools
    pin(count(default=1))

import argparse                                                # noqa: E402
import copy                                                    # noqa: E402
import importlib.util                                          # noqa: E402
import json                                                    # noqa: E402
import platform                                                # noqa: E402
import statistics                                              # noqa: E402
import time                                                    # noqa: E402
import tomllib                                                 # noqa: E402
import warnings                                                # noqa: E402
from pathlib import Path                                       # noqa: E402

import numpy as np                                             # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from hydrolab.io import Scene, write_atomic                    # noqa: E402
from hydrolab.io.scene import SCENES                           # noqa: E402
from hydrolab.solve import integrate                           # noqa: E402
from scene_peer import run_ngsolve, run_peer, scene_inputs     # noqa: E402

OUT = HERE / "results"
#: name -> (scene file, geometry overrides, time overrides), full and quick
RUNS = {"full": {"Mandel 80 × 16 Q4, 457 geometric BDF2 steps":
                 ("gallery_mandel.toml", {"nx": 80, "ny": 16}, {"n_steps": 457}),
                 "Cryer n = 16 Q4, the scene's 60 geometric BDF2 steps":
                 ("gallery_cryer.toml", {"n": 16}, {})},
        "quick": {"Mandel 8 × 2 Q4, 20 geometric BDF2 steps":
                  ("gallery_mandel.toml", {"nx": 8, "ny": 2}, {"n_steps": 20}),
                  "Cryer n = 4 Q4, 20 geometric BDF2 steps":
                  ("gallery_cryer.toml", {"n": 4}, {"n_steps": 20})}}
CODES = ("hydrolab", "peer superlu", "peer same", "peer ngsolve")
TARGET = 2.0
LABELS = {"peer superlu": "scikit-fem, SuperLU", "peer same": "scikit-fem, same solver",
          "peer ngsolve": "NGSolve, PARDISO"}
SHORT = {"c:centre": "c", "plate": "w"}


def scene_data(file: str, geometry: dict, times: dict) -> dict:
    """The scene's TOML tables with the overrides (a fresh deep copy)."""
    with (SCENES / file).open("rb") as f:
        data = tomllib.load(f)
    data = copy.deepcopy(data)
    data["geometry"].update(geometry)
    data["time"].update(times)
    return data


def hydrolab_run(data: dict) -> dict:
    """Scene → last step: histories "t" (nt,) s, "c:centre" (nt,) mol/m³ (the node at the
    origin, where the scenes' probe sits) and, with a plate, "plate" (nt,) m."""
    sc = Scene(data, f"{data['name']}.toml")
    problem = sc.problem
    centre = int(np.argmin(np.hypot(*problem.mesh.nodes.T)))
    rows = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for t, s in integrate(problem, sc.times(), **sc.integrator_options()):
            rows.append((t, s.c[centre], s.plate[0] if s.plate.size else np.nan))
    rows = np.array(rows)
    out = {"t": rows[:, 0], "c:centre": rows[:, 1]}
    if problem.plates:
        out["plate"] = rows[:, 2]
    return out


def peer_inputs(data: dict) -> dict:
    """The peer's inputs (mesh arrays, material, load, times) from the scene: not timed."""
    return scene_inputs(Scene(data, f"{data['name']}.toml"))


def timed(fn, *args) -> tuple[float, dict]:
    start = time.perf_counter()
    out = fn(*args)
    return time.perf_counter() - start, out


def gaps(ours: dict, peer: dict) -> dict:
    """Per history, max |peer − hydrolab| / max |hydrolab| over the run."""
    return {k: float(np.abs(peer[k] - ours[k]).max() / np.abs(ours[k]).max())
            for k in ("c:centre", "plate") if k in ours}


def runners(data: dict, inputs: dict) -> dict:
    """{code: a callable of no arguments running it end to end}; NGSolve's only where NGSolve
    is installed."""
    out = {"hydrolab": lambda: hydrolab_run(data),
           "peer superlu": lambda: run_peer(inputs, "superlu"),
           "peer same": lambda: run_peer(inputs, "same")}
    if importlib.util.find_spec("ngsolve") is not None:
        importlib.import_module("ngsolve")                 # loaded before the clocks start,
        importlib.import_module("netgen.meshing")          # as scikit-fem and hydrolab are
        out["peer ngsolve"] = lambda: run_ngsolve(inputs)
    return out


def measure_one(data: dict, repeat: int) -> dict:
    """Times of the codes over ``repeat`` rounds (the order rotating), and the histories' gaps."""
    inputs = peer_inputs(data)
    run = runners(data, inputs)
    codes = [c for c in CODES if c in run]
    walls = {c: [] for c in codes}
    last = {}
    for r in range(repeat):
        for code in codes[r % len(codes):] + codes[:r % len(codes)]:
            wall, last[code] = timed(run[code])
            walls[code].append(wall)
    medians = {c: statistics.median(w) for c, w in walls.items()}
    return {"unknowns": 3 * inputs["nodes"].shape[0], "cells": int(inputs["cells"].shape[0]),
            "steps": int(inputs["times"].size - 1),
            "factorizations": {c: int(last[c]["n_factorizations"]) for c in codes[1:]},
            "walls": walls, "median_s": medians,
            "ratio": {c: medians[c] / medians["hydrolab"] for c in codes[1:]},
            "agreement": {c: gaps(last["hydrolab"], last[c]) for c in codes[1:]}}


def report(results: dict, repeat: int, threads: int) -> str:
    lines = ["# hydrolab against its peers on the shipped scenes' grids", "",
             f"{threads} thread(s) for every code; medians of {repeat} rounds, the codes "
             "alternating (`benchmarks/scene_cost.py`).  End to end: hydrolab from the scene's "
             "data (validation, problem, assembly, undrained start, every factorization and "
             "step); the peers (`benchmarks/scene_peer.py`: scikit-fem with SciPy's SuperLU or "
             "with hydrolab's own solver choice, and NGSolve with PARDISO) from the "
             "mesh arrays.  Each step of the geometric grids has its own size, so each factors "
             f"a new matrix.  Ratio = peer time / hydrolab time (target ≥ {TARGET:g}).  "
             "Agreement: the largest gap of the peer's history from hydrolab's over the run, "
             "relative to the largest value of hydrolab's (centre concentration c; Mandel's "
             "plate settlement w).", "",
             "| run | unknowns | steps | hydrolab (s) | " + " | ".join(
                 f"{LABELS[c]} (s) | ratio" for c in CODES[1:]) + " |",
             "|---|---|---|---|" + "---|---|" * (len(CODES) - 1)]
    for name, r in results.items():
        m, q = r["median_s"], r["ratio"]
        cells = [f"{m[c]:.3f} | **{q[c]:.2f}**" if c in m else "— | —" for c in CODES[1:]]
        lines.append(f"| {name} | {r['unknowns']} | {r['steps']} | {m['hydrolab']:.3f} | "
                     + " | ".join(cells) + " |")
    lines += ["", "| run | " + " | ".join(f"agreement, {LABELS[c]}" for c in CODES[1:]) + " |",
              "|---|" + "---|" * (len(CODES) - 1)]
    for name, r in results.items():
        agree = [", ".join(f"{SHORT[k]} {v:.1e}" for k, v in r["agreement"][c].items())
                 if c in r["agreement"] else "—" for c in CODES[1:]]
        lines.append(f"| {name} | " + " | ".join(agree) + " |")
    return "\n".join(lines)


def write(out: Path, quick: bool, text: str, payload: dict) -> tuple[Path, Path]:
    stem = "scene_cost_quick" if quick else "scene_cost"
    md = write_atomic(out / f"{stem}.md", lambda p: p.write_text(text + "\n"))
    text_json = json.dumps(payload, indent=2, ensure_ascii=False) + "\n"
    js = write_atomic(out / f"{stem}.json", lambda p: p.write_text(text_json))
    return md, js


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="small grids, one round")
    ap.add_argument("--threads", type=int, default=1, help="read before NumPy loads (see module)")
    ap.add_argument("--out", type=Path, default=OUT)
    args = ap.parse_args(argv)
    repeat = 1 if args.quick else args.repeat
    results = {}
    for name, (file, geometry, times) in RUNS["quick" if args.quick else "full"].items():
        results[name] = measure_one(scene_data(file, geometry, times), repeat)
        print(f"{name}: {results[name]['median_s']}, ratios {results[name]['ratio']}", flush=True)
    text = report(results, repeat, args.threads)
    payload = {"threads": args.threads, "repeat": repeat, "quick": args.quick, "target": TARGET,
               "machine": {"python": platform.python_version(), "processor": platform.machine(),
                           "cores": os.cpu_count()},
               "thread_env": {v: os.environ.get(v) for v in THREAD_VARS}, "runs": results}
    md, js = write(args.out, args.quick, text, payload)
    print(text)
    print(f"wrote {md} and {js}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
