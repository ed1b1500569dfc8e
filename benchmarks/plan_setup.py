"""What one sparsity plan saves (or costs): the set-up of a run — assembling the terms,
building the operators and the first step matrix — and a whole small run, for this checkout
and, with ``--before DIR``, another checkout of hydrolab (a git worktree of an older commit),
each case in its own process, the two trees interleaved, medians.

Cases: a 17-node line2 layer under a concentration load (set-up alone; 40 backward-Euler
steps end to end), and a Q4 plate of 400 × 400 cells (482,403 unknowns; set-up time and the
process's peak memory).  The final states of the layer are compared between the trees.
Writes ``benchmarks/results/plan_setup.md``.  Run:
``.venv/bin/python benchmarks/plan_setup.py --before /tmp/before``
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "benchmarks" / "results" / "plan_setup.md"


def child(case: str) -> dict:
    """Run one case in this process (the hydrolab on sys.path) and return its measures."""
    import resource
    import time
    import warnings

    import numpy as np
    warnings.simplefilter("ignore")
    from hydrolab.problem import assemble_system, layer
    from hydrolab.solve.integrate import integrate
    from hydrolab.solve.stepping import Operators

    def setup(p):
        t = time.perf_counter()
        ops = Operators(assemble_system(p))
        ops.step_matrix(1.0, 1.0, 1.0)
        return time.perf_counter() - t

    if case == "layer":
        times = np.linspace(0.0, 1e4, 41)
        run = lambda: list(integrate(layer(n_el=16, c_b=1.0), times))
        run()
        ends = []
        for _ in range(30):
            t = time.perf_counter()
            last = run()[-1][1]
            ends.append(time.perf_counter() - t)
        sets = [setup(layer(n_el=16, c_b=1.0)) for _ in range(30)]
        return {"run_ms": 1e3 * float(np.median(ends)), "setup_ms": 1e3 * float(np.median(sets)),
                "u": np.ravel(last.u).tolist(), "c": np.ravel(last.c).tolist()}
    from hydrolab import Material
    from hydrolab.fem.elements import get
    from hydrolab.mesh import rectangle
    from hydrolab.problem import Dirichlet, Problem
    mesh = rectangle(1e-3, 1e-3, 400, 400, "q4")
    p = Problem(mesh, get("q4"), Material(), dirichlet=(
        Dirichlet("ux", "left", 0.0), Dirichlet("uy", "bottom", 0.0), Dirichlet("c", "top", 1.0)))
    seconds = setup(p)
    return {"setup_s": seconds, "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
            "unknowns": 3 * mesh.n_nodes}


def _in(tree: Path, case: str) -> dict:
    env = {**os.environ, "PYTHONPATH": str(tree), "OMP_NUM_THREADS": "1"}
    out = subprocess.run([sys.executable, __file__, "--child", case], env=env, cwd=tree,
                         capture_output=True, text=True, check=True)
    return json.loads(out.stdout.splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", type=Path, help="another checkout of hydrolab to compare with")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    if args.child:
        print(json.dumps(child(args.child)))
        return
    import numpy as np
    trees = {"now": ROOT} | ({"before": args.before.resolve()} if args.before else {})
    got: dict = {k: {"layer": [], "plate": []} for k in trees}
    for _ in range(args.repeats):                           # interleaved
        for case in ("layer", "plate"):
            for name, tree in trees.items():
                got[name][case].append(_in(tree, case))
    med = lambda name, case, key: float(np.median([r[key] for r in got[name][case]]))
    rows = []
    for name in trees:
        rows.append(f"| {name} | {med(name, 'layer', 'setup_ms'):.1f} | {med(name, 'layer', 'run_ms'):.1f} | "
                    f"{med(name, 'plate', 'setup_s'):.2f} | {med(name, 'plate', 'peak_mb'):.0f} |")
    agree = ""
    if args.before:
        a, b = got["now"]["layer"][0], got["before"]["layer"][0]
        du = np.abs(np.subtract(a["u"], b["u"])).max() / np.abs(b["u"]).max()
        dc = np.abs(np.subtract(a["c"], b["c"])).max() / np.abs(b["c"]).max()
        agree = f"\nThe layer's final states agree to {max(du, dc):.1e} (relative, max over u and c).\n"
    n = got["now"]["plate"][0]["unknowns"]
    text = (f"# The set-up of a run on one sparsity plan\n\n"
            f"Medians of {args.repeats} interleaved processes per tree (`benchmarks/plan_setup.py`); one "
            f"BLAS thread.\n\n| tree | 17-node layer: set-up (ms) | 17-node layer: 40 BE steps end to end (ms) | "
            f"Q4 plate ({n} unknowns): set-up (s) | Q4 plate: peak memory (MB) |\n|---|---|---|---|---|\n"
            + "\n".join(rows) + "\n" + agree)
    OUT.write_text(text)
    print(text)


if __name__ == "__main__":
    main()
