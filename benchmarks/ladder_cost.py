"""What the rungs of the model ladder cost against the linear model, on the same mesh and time grid.

For each scene, the linear model, rung 1 with full, chord and modified Newton and rung 2 with
full and chord Newton (on 1D layers, plates in plane strain and bodies of revolution; refused
in plane stress) run interleaved (``--repeat`` rounds, medians reported), each timed end to
end: assembly, the initial state, every step and every factorisation.  Reported: Newton
iterations per step (mean and largest), time per step, the total and its ratio to the linear
run, and what the extra cost buys, the linear model's largest difference from the variant (of c
relative to max|c|, of u relative to max|u|; on the linear row, against rung 1).  A variant
without a solution says so in its row (Example 1's drained free surfaces at c = 200 mol/m³
are past rung 2's plane-strain bound, RT c ≈ μ).  Results are printed and written to
``benchmarks/results/ladder.md`` (``ladder_quick.md`` with ``--quick``) and, with ``--json``,
as the last line of the output.

    .venv/bin/python benchmarks/ladder_cost.py [--repeat 3] [--quick] [--json]
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import statistics
import time
import warnings
from pathlib import Path

import numpy as np

from hydrolab.course.examples import load
from hydrolab.io import write_atomic
from hydrolab.problem import layer
from hydrolab.solve import MonotonicityWarning, Newton, NewtonError, integrate

OUT = Path(__file__).resolve().parent / "results" / "ladder.md"


def scenes(quick: bool = False) -> dict:
    """name -> (problem, times, integrator options) at the scene's own settings (``quick``:
    one 1D layer and Example 3); Example 4 also with the undrained start, the one a free end
    at c/c0 = 2.8 allows on rung 2."""
    out = {}
    for c_ratio in (0.63,) if quick else (0.63, 2.8):
        p = layer(c_b=c_ratio * 159.0, n_el=64, element="line3")
        t = np.concatenate([[0.0], np.geomspace(1.0, 4e3, 80)])
        out[f"1D layer, c_b/c0 = {c_ratio}"] = (p, t, {"scheme": "bdf2", "capacity": "lumped"})
    names = ("example3_traction",) if quick else ("example1_free_swelling", "example3_traction",
                                                  "example4_symmetric_load")
    for name in names:
        sc = load(name)
        out[name] = (sc.problem, sc.times(), sc.integrator_options())
    if not quick:
        sc = load("example4_symmetric_load")
        out["example4, undrained start"] = (dataclasses.replace(sc.problem, initial_equilibrium="undrained"),
                                            sc.times(), sc.integrator_options())
    return out


VARIANTS = {"linear": ("linear", None), "rung 1, full Newton": ("log-small-strain", "full"),
            "rung 1, chord Newton": ("log-small-strain", "chord"),
            "rung 1, modified Newton": ("log-small-strain", "modified"),
            "rung 2, full Newton": ("finite-strain", "full"),
            "rung 2, chord Newton": ("finite-strain", "chord")}


def variants(problem, quick: bool = False) -> dict:
    """The variants a problem can run: rung 2 but in plane stress (``quick``: the linear model
    and full Newton on each rung)."""
    return {k: v for k, v in VARIANTS.items() if (v[0] != "finite-strain" or not problem.case.plane_stress)
            and not (quick and v[1] in ("chord", "modified"))}


def one_run(problem, times, options, model, newton):
    log = []
    p = dataclasses.replace(problem, model=model)
    kw = dict(options, **({} if newton is None else {"newton": Newton(newton), "log": log}))
    start = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MonotonicityWarning)
        try:
            states = [s for _, s in integrate(p, times, **kw)]
        except NewtonError as err:                  # reported, not hidden: the row says so
            return None, str(err), log
    return time.perf_counter() - start, states, log


def measure(repeat: int, quick: bool = False) -> list[dict]:
    rows = []
    for name, (problem, times, options) in scenes(quick).items():
        runs_of = variants(problem, quick)
        walls, failures, logs, states_of = {v: [] for v in runs_of}, {}, {}, {}
        for _ in range(repeat):                                   # interleaved rounds
            for v, (model, newton) in runs_of.items():
                wall, states, log = one_run(problem, times, options, model, newton)
                walls[v].append(wall)
                if wall is None:
                    failures[v] = states
                    continue
                states_of[v], logs[v] = states, log
        steps = len(times) - 1
        base = statistics.median(walls["linear"])
        lin = states_of["linear"]
        c_scale = max(np.abs(s.c).max() for s in lin)
        u_scale = max(np.abs(s.u).max() for s in lin)
        for v in runs_of:
            its = [r["iterations"] for r in logs.get(v, [])] or [0]
            other = states_of.get(v if v != "linear" else "rung 1, full Newton")
            diff_c = max(np.abs(a.c - b.c).max() for a, b in zip(lin, other)) / c_scale if other else np.nan
            diff_u = max(np.abs(a.u - b.u).max() for a, b in zip(lin, other)) / u_scale if other else np.nan
            row = dict(scene=name, variant=v, unknowns=problem.mesh.n_nodes * (problem.mesh.dim + 1),
                       steps=steps, diff_c=diff_c, diff_u=diff_u, failed=failures.get(v))
            if v not in failures:
                wall = statistics.median(walls[v])
                row.update(iters_mean=float(np.mean(its)), iters_max=int(max(its)),
                           per_step=wall / steps, total=wall, ratio=wall / base)
            rows.append(row)
    return rows


def table(rows) -> str:
    head = ("| scene | unknowns | steps | variant | Newton its/step (mean, max) | time/step (ms) | "
            "total (s) | / linear | linear vs this variant: c, u |")
    lines = [head, "|" + "---|" * 9]
    for r in rows:
        if r["failed"]:
            lines.append(f"| {r['scene']} | {r['unknowns']} | {r['steps']} | {r['variant']} | "
                         f"did not converge: {r['failed'].split(';')[0]} | — | — | — | — |")
            continue
        its = "—" if r["variant"] == "linear" else f"{r['iters_mean']:.1f}, {r['iters_max']}"
        lines.append(f"| {r['scene']} | {r['unknowns']} | {r['steps']} | {r['variant']} | {its} | "
                     f"{1e3 * r['per_step']:.2f} | {r['total']:.3f} | {r['ratio']:.2f} | "
                     f"{r['diff_c']:.1%}, {r['diff_u']:.1%} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--quick", action="store_true",
                    help="one 1D layer and Example 3, full Newton only, one round")
    ap.add_argument("--json", action="store_true", help="print the rows as JSON, last line")
    ap.add_argument("--out", default=str(OUT.parent), help="results folder")
    args = ap.parse_args(argv)
    repeat = 1 if args.quick else args.repeat
    rows = measure(repeat, args.quick)
    text = table(rows)
    print(text)
    out = Path(args.out) / ("ladder_quick.md" if args.quick else OUT.name)
    page = ("# The model ladder against the linear model (benchmarks/ladder_cost.py)\n\n"
            f"Medians of {repeat} interleaved rounds, end to end, on this machine's 2 cores; the "
            "same mesh, time grid and linear solver for every variant.\n\n" + text + "\n")
    write_atomic(out, lambda tmp: Path(tmp).write_text(page))
    print(f"wrote {out}")
    if args.json:
        print(json.dumps({"repeat": repeat, "rows": rows}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
