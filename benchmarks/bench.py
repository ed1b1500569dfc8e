"""Speed against error: work–precision, scaling, machine bounds, and scikit-fem as a peer.

    python benchmarks/bench.py            # full (make bench, ~7 min on 2 cores)
    python benchmarks/bench.py --quick    # small sizes, ~1 min (part of make test)

Writes ``benchmarks/results/bench[_quick].json`` and ``.md``.  Timings are best-of-k wall
times measured in one run; compare ratios, not absolute numbers.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from hydrolab import Material                                 # noqa: E402
from hydrolab.io import write_atomic                          # noqa: E402
from hydrolab.post import l2_error, l2_norm                   # noqa: E402
from hydrolab.problem import layer                            # noqa: E402
from hydrolab.solve import integrate, integrate_adaptive      # noqa: E402
from hydrolab.verify import analytic                          # noqa: E402
import work_precision as wp                                   # noqa: E402
import scaling                                                # noqa: E402


def best_of(fn, repeat=3):
    """(min wall time over ``repeat`` calls, last result)."""
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def machine(quick: bool) -> dict:
    """Memory bandwidth (triad a = b + s c, bytes counted 3 × 8 per entry) and dense flops."""
    n = 2_000_000 if quick else 20_000_000
    b, c = np.random.rand(n), np.random.rand(n)
    a = np.empty(n)
    t, _ = best_of(lambda: np.add(b, np.multiply(c, 1.5, out=a), out=a), 5)
    k = 400 if quick else 1500
    x, y = np.random.rand(k, k), np.random.rand(k, k)
    tf, _ = best_of(lambda: x @ y, 3)
    return {"bandwidth_GBps": 3 * 8 * n / t / 1e9, "dense_GFlops": 2 * k**3 / tf / 1e9,
            "cpu": platform.processor() or platform.machine(), "cores": os.cpu_count()}


def write(results: dict, out: Path, quick: bool) -> list[Path]:
    """JSON and Markdown, each written to a temporary file and renamed (never half a file)."""
    stem = "bench_quick" if quick else "bench"
    texts = ((".json", json.dumps(results, indent=1)), (".md", markdown(results)))
    return [write_atomic(out / f"{stem}{suffix}", lambda tmp, text=text: tmp.write_text(text))
            for suffix, text in texts]


def markdown(r: dict) -> str:
    m = r["machine"]
    lines = [f"# hydrolab benchmarks ({'quick' if r['quick'] else 'full'})", "",
             f"Machine: {m['cores']} cores, triad bandwidth {m['bandwidth_GBps']:.1f} GB/s, "
             f"dense {m['dense_GFlops']:.1f} GFlop/s.", ""]
    for name, case in r["work_precision"].items():
        lines += [f"## Work–precision: {name}", "", case["what"], "",
                  "| error level | cheapest setting | time (s) | error |", "|---|---|---|---|"]
        for row in case["cheapest"]:
            lines.append(f"| ≤ {row['level']:.0e} | {row['setting']} | {row['time']:.4f} | "
                         f"{row['error']:.2e} |")
        for t in case.get("targets", []):
            lines += ["", f"**Target** {t['what']}: measured ratio **{t['ratio']:.2f}** "
                      f"({'met' if t['met'] else 'NOT met'}; hydrolab {t['ours']:.4f} s, peer "
                      f"{t['peer']:.4f} s)."]
        lines.append("")
    s = r["scaling"]
    lines += ["## Scaling (2D coupled, Q4, backward Euler)", "",
              "| unknowns | setup | assembly | factorization | one step | 100 steps | peak RSS (MiB) | "
              "step / factor-read bound |", "|---|---|---|---|---|---|---|---|"]
    for row in s["rows"]:
        lines.append(f"| {row['unknowns']} | {row['setup']:.3f} | {row['assembly']:.3f} | "
                     f"{row['factorization']:.3f} | {row['one_step']:.4f} | {row['steps_100']:.3f} | "
                     f"{row['peak_rss_MiB']:.0f} | {row['step_over_bound']:.2f} |")
    lines += ["", "Fitted growth exponents (time ∝ unknowns^p): " +
              ", ".join(f"{k} {v:.2f}" for k, v in s["exponents"].items()), ""]
    if s.get("peer"):
        lines += ["| unknowns | skfem assembly | skfem factorization | skfem 100 steps | "
                  "assembly ratio (per element) | total ratio (setup to 101 steps) |", "|---|---|---|---|---|---|"]
        for row in s["peer"]:
            lines.append(f"| {row['unknowns']} | {row['assembly']:.3f} | {row['factorization']:.3f} | "
                         f"{row['steps_100']:.3f} | {row['assembly_ratio']:.2f} | {row['total_ratio']:.2f} |")
    for t in s.get("targets", []):
        lines += ["", f"**Target** {t['what']}: measured **{t['value']:.2f}** "
                  f"({'met' if t['met'] else 'NOT met'})."]
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small sizes (about a minute)")
    parser.add_argument("--out", default=str(HERE / "results"), help="results folder")
    parser.add_argument("--one", nargs=3, metavar=("WHAT", "N", "SOLVER"),
                        help=argparse.SUPPRESS)              # a scaling run in a subprocess
    args = parser.parse_args(argv)
    if args.one:
        print(json.dumps(scaling.one(args.one[0], int(args.one[1]), args.one[2])))
        return 0
    t0 = time.perf_counter()
    results = {"quick": args.quick, "machine": machine(args.quick)}
    results["work_precision"] = {"layer_1d": wp.layer_1d(args.quick, best_of),
                                 "rollers_plate_2d": wp.rollers_2d(args.quick, best_of),
                                 "manufactured_2d": wp.manufactured_2d(args.quick, best_of)}
    results["scaling"] = scaling.study(args.quick, results["machine"], __file__)
    results["wall_time_s"] = time.perf_counter() - t0
    for path in write(results, Path(args.out), args.quick):
        print(f"wrote {path}")
    print(markdown(results))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
