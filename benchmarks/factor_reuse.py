"""One analysis per pattern, many numerical factorizations: the before/after of reusing a
pattern's symbolic analysis (ordering, elimination tree) for every step size.

Two runs, each with every sparse solver that allows the reuse (qdldl: its solver's
``update``; PARDISO: one analysis, phase 22 into factor slots), each timed end to end
with the reuse (the code as it is) and without it (every factorization from scratch, as
before), interleaved, on one thread:

* Mandel's problem on an 80 × 16 Q4 grid, 457 geometric BDF2 steps (every step a new size);
* a Q4 plate of about 10⁵ unknowns under a concentration load, 40 geometric BDF2 steps.

The states of the two variants are compared (they must agree to round-off).  Prints a table
and writes ``benchmarks/results/factor_reuse.md``.  Run:
``OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 .venv/bin/python benchmarks/factor_reuse.py``
"""
from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

for _var in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np                                                  # noqa: E402

import hydrolab.solve.linsolve as linsolve                          # noqa: E402
import hydrolab.solve.pardiso as pardiso                            # noqa: E402
from hydrolab.course.examples import SCENES                         # noqa: E402
from hydrolab.io import Scene                                       # noqa: E402
from hydrolab.solve import integrate                                # noqa: E402

OUT = Path(__file__).resolve().parent / "results" / "factor_reuse.md"


def mandel():
    sc = Scene.from_toml(SCENES / "gallery_mandel.toml")
    data = sc.data
    data["geometry"].update(nx=80, ny=16)
    data["time"].update(n_steps=457)
    sc = Scene(data, "mandel_80x16.toml")
    return sc.problem, sc.times(), "Mandel 80 × 16 Q4, 457 geometric BDF2 steps"


def plate(n: int):
    from hydrolab import Material
    from hydrolab.fem.elements import get
    from hydrolab.mesh import rectangle
    from hydrolab.problem import Dirichlet, Problem, rollers
    p = Problem(rectangle(1e-3, 1e-3, n, n, "q4"), get("q4"), Material(),
                dirichlet=rollers("left", "bottom") + (Dirichlet("c", "top", 10.0),))
    times = np.concatenate([[0.0], np.geomspace(1.0, 2e4, 40)])
    return p, times, f"Q4 plate {n} × {n} ({3 * (n + 1) ** 2} unknowns), 40 geometric BDF2 steps"


class Scratch:
    """Every factorization from scratch: qdldl ordered anew, PARDISO analysed anew."""

    def __enter__(self):
        self.q, self.p = linsolve.Factorized._qdldl, pardiso.factor
        q = self.q
        linsolve.Factorized._qdldl = staticmethod(lambda a, n_u, plan: q(a, n_u, None))
        pardiso.factor = lambda a, plan=None: pardiso._own(a)
        return self

    def __exit__(self, *exc):
        linsolve.Factorized._qdldl, pardiso.factor = staticmethod(self.q), self.p


def timed(problem, times, solver: str) -> tuple[float, np.ndarray]:
    start = time.perf_counter()
    *_, (_, last) = integrate(problem, times, "bdf2", solver=solver)
    return time.perf_counter() - start, np.concatenate([np.ravel(last.u), last.c])


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plate", type=int, default=182, help="cells a side (182: ~10^5 unknowns)")
    parser.add_argument("--repeats", type=int, default=2)
    args = parser.parse_args(argv)
    rows = []
    for problem, times, what in (mandel(), plate(args.plate)):
        for solver in ("qdldl", "pardiso"):
            before, after = [], []
            for _ in range(args.repeats):                 # interleaved: before, after, ...
                with Scratch():
                    t0, y0 = timed(problem, times, solver)
                t1, y1 = timed(problem, times, solver)
                before.append(t0), after.append(t1)
                gap = float(np.abs(y0 - y1).max() / np.abs(y0).max())
            rows.append((what, solver, min(before), min(after), gap))
            print(f"{what}: {solver}: {min(before):.2f} s from scratch, {min(after):.2f} s "
                  f"reusing the analysis ({min(before) / min(after):.2f}×), states agree to {gap:.1e}",
                  flush=True)
    lines = ["| run | solver | from scratch (s) | analysis reused (s) | ratio | states agree to |",
             "|---|---|---|---|---|---|"]
    lines += [f"| {w} | {s} | {b:.2f} | {a:.2f} | {b / a:.2f}× | {g:.1e} |" for w, s, b, a, g in rows]
    OUT.write_text("# Reusing a pattern's analysis\n\nOne thread, best of "
                   f"{args.repeats} interleaved runs, end to end (`benchmarks/factor_reuse.py`).\n\n"
                   + "\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
