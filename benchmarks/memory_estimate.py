"""The memory pre-flight (``hydrolab.io.memory.estimate``, what ``hydrolab run`` checks before
any work) against the peak a run really reaches.

Each scene (a Q4 plate under a concentration load, 40 BDF2 steps, every level kept) runs in
a fresh process: the peak resident memory (``VmHWM``, reset after the warm-up) less the
resident memory after the imports and a warm-up (a small plate stepped by every solver, so that the libraries' buffers
of first use, OpenBLAS's and MKL's, are counted before) is the run's own peak, read against the estimate's total, on a uniform and a
geometric time grid (one factor at a time on the second: each step size is released when it
is done), at about 10⁴ and 10⁵ unknowns.  Prints a table and writes
``benchmarks/results/memory_estimate.md``.  Run:  ``.venv/bin/python benchmarks/memory_estimate.py``
"""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

OUT = Path(__file__).resolve().parent / "results" / "memory_estimate.md"

CHILD = r"""
import json, sys
def rss(key="VmRSS"):
    for line in open("/proc/self/status"):
        if line.startswith(key + ":"):
            return float(line.split()[1]) * 1024
import numpy, scipy.sparse, hydrolab.io, hydrolab.solve, qdldl
try:
    import pypardiso
except ImportError:
    pass
from hydrolab.io import Scene, run
from hydrolab.io.memory import estimate, total
data = json.loads(sys.argv[1])
import numpy as np
from hydrolab import Material
from hydrolab.fem.elements import get
from hydrolab.mesh import rectangle
from hydrolab.problem import Dirichlet, Problem, rollers
from hydrolab.solve import integrate
warm = Problem(rectangle(1e-3, 1e-3, 30, 30, "q4"), get("q4"), Material(),
               dirichlet=rollers("left", "bottom") + (Dirichlet("c", "top", 10.0),))
for solver in ("dense", "qdldl", "pardiso", "superlu"):  # the libraries' first-use buffers
    try:
        list(integrate(warm, [0.0, 1.0, 2.0], "bdf2", solver=solver))
    except ImportError:
        pass
del warm
import gc; gc.collect()
with open("/proc/self/clear_refs", "w") as f:   # reset the peak (VmHWM) to the resident now
    f.write("5")
base = rss()
result = run(Scene(data, "bench.toml"))
peak = rss("VmHWM") - base
parts = estimate(data)
print(json.dumps({"estimate": parts, "total": total(parts), "peak": peak, "levels": int(result.times.size)}))
"""


def scene(n: int, grid: str) -> dict:
    time = {"t_end": 2e4, "n_steps": 40, "scheme": "bdf2", "grid": grid}
    if grid == "geometric":
        time["first_step"] = 1.0
    return {"name": "bench", "geometry": {"kind": "rectangle", "lx": 1e-3, "ly": 1e-3, "nx": n,
                                          "ny": n, "element": "q4"},
            "material": {"plane": "strain"},
            "dirichlet": [{"field": "ux", "boundary": "left", "value": 0.0},
                          {"field": "uy", "boundary": "bottom", "value": 0.0},
                          {"field": "c", "boundary": "top", "value": 10.0}],
            "time": time}


def measure(n: int, grid: str) -> dict:
    out = subprocess.run([sys.executable, "-c", CHILD, json.dumps(scene(n, grid))],
                         capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    sizes = [int(a) for a in (sys.argv[1:] if argv is None else argv)] or [57, 182]
    rows = []
    for n in sizes:
        for grid in ("uniform", "geometric"):
            m = measure(n, grid)
            est = m["total"]
            parts = ", ".join(f"{k} {v / 2**20:.0f}" for k, v in m["estimate"].items())
            rows.append((3 * (n + 1) ** 2, grid, est, m["peak"], parts))
            print(f"{3 * (n + 1) ** 2} unknowns, {grid}: estimate {est / 2**20:.0f} MiB "
                  f"({parts}), measured peak {m['peak'] / 2**20:.0f} MiB, "
                  f"ratio {est / m['peak']:.2f}", flush=True)
    lines = ["| unknowns | grid | estimate (MiB) | measured peak (MiB) | estimate / peak | parts (MiB) |",
             "|---|---|---|---|---|---|"]
    lines += [f"| {u} | {g} | {e / 2**20:.0f} | {p / 2**20:.0f} | {e / p:.2f} | {parts} |"
              for u, g, e, p, parts in rows]
    OUT.write_text("# The memory pre-flight against the measured peak\n\n"
                   "`benchmarks/memory_estimate.py`: each run in a fresh process, its peak "
                   "resident memory (VmHWM, reset after a warm-up that steps a small plate by "
                   "every solver) less the resident memory then.  The 1e4 and 1e5 uniform "
                   "rows fixed the two factor constants (fitted); the geometric rows are the "
                   "check.\n\n"
                   + "\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
