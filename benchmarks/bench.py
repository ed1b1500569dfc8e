"""Speed against error: work–precision, scaling, machine bounds, and peers configured as
their documentation recommends.

    python benchmarks/bench.py            # full (make bench, about 15 min on 2 cores)
    python benchmarks/bench.py --quick    # small sizes, about a minute (part of make test)

Every code runs with the same number of threads (``--threads``, default all cores: set for
OpenMP, MKL and OpenBLAS before NumPy is loaded, in this process and in every child).
Writes ``benchmarks/results/bench[_quick].json`` and ``.md``.  Compare ratios measured in
one run, not absolute numbers: the machine is shared.
"""
from __future__ import annotations

import argparse
import os
import sys


sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from threads import THREAD_VARS, count, pin                    # noqa: E402

if __name__ == "__main__":                     # before NumPy loads its thread pools
    pin(count())

import json                                                    # noqa: E402
import platform                                                # noqa: E402
import time                                                    # noqa: E402
from concurrent.futures import ThreadPoolExecutor              # noqa: E402
from pathlib import Path                                       # noqa: E402

import numpy as np                                             # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from hydrolab.io import write_atomic                          # noqa: E402
import work_precision as wp                                   # noqa: E402
import scaling                                                # noqa: E402
import targets                                                # noqa: E402


def _l3_bytes() -> int:
    """The largest cache's size (bytes) from sysfs, or 32 MiB if it cannot be read."""
    sizes = []
    for f in Path("/sys/devices/system/cpu/cpu0/cache").glob("index*/size"):
        text = f.read_text().strip()
        mult = {"K": 2**10, "M": 2**20, "G": 2**30}.get(text[-1], 1)
        sizes.append(int(text.rstrip("KMG")) * mult)
    return max(sizes, default=32 * 2**20)


def machine(quick: bool, threads: int) -> dict:
    """Read bandwidth (a sum over an array 8× the largest cache and ≥ 1 GiB (256 MiB with
    ``quick``), split among ``threads`` threads, 8 bytes counted per entry: only reads, like
    the factor's substitutions) and dense flops."""
    n = max(8 * _l3_bytes(), (2**28 if quick else 2**30)) // 8
    x = np.ones(n)
    parts = np.array_split(x, threads)
    with ThreadPoolExecutor(threads) as pool:
        t = wp.median_time(lambda: list(pool.map(np.sum, parts)), 5)[0]
    k = 400 if quick else 1500
    a, b = np.random.rand(k, k), np.random.rand(k, k)
    tf = wp.median_time(lambda: a @ b, 3)[0]
    return {"read_GBps": 8 * n / t / 1e9, "probe_MiB": 8 * n / 2**20,
            "cache_MiB": _l3_bytes() / 2**20, "dense_GFlops": 2 * k**3 / tf / 1e9,
            "threads": threads, "cpu": platform.processor() or platform.machine(),
            "cores": os.cpu_count()}


def write(results: dict, out: Path, quick: bool) -> list[Path]:
    """JSON and Markdown, each written to a temporary file and renamed (never half a file)."""
    stem = "bench_quick" if quick else "bench"
    texts = ((".json", json.dumps(results, indent=1)), (".md", markdown(results)))
    return [write_atomic(out / f"{stem}{suffix}", lambda tmp, text=text: tmp.write_text(text))
            for suffix, text in texts]


QUOTE = ("Quote the **best against best** ratios (what a user gains: each side's cheapest "
         "setting at the error level, re-timed alternately) and, for the code's own efficiency, "
         "the **same discretisation, same solver** ratios. Ratios above 1 mean hydrolab is "
         "faster. Every run starts from the exact initial state (c = 0 at t = 0, c_b from "
         "t = 0+) and is timed end to end.")


def _fmt(v, spec=".3g"):
    return "—" if v is None else format(v, spec)


def _table(intro: str, header: tuple, rows: list[str]) -> list[str]:
    """A Markdown table after a blank line and its introduction."""
    return ["", intro, "", "| " + " | ".join(header) + " |", "|" + "---|" * len(header)] + rows


def _wp_section(name, case) -> list[str]:
    lines = [f"## Work–precision: {name}", "", case["what"], ""]
    lines += _peer_tables(case, case)
    for peer_name, part in case.get("other_peers", {}).items():
        lines += ["", f"### Second peer: {peer_name}", ""] + _peer_tables(case, part)
    return lines + [""]


def _peer_tables(case, part) -> list[str]:
    """The cheapest settings of hydrolab (``case``) and of one peer (``part``), their duels
    and the matched pairs."""
    lines = [f"Peer: {part['peer']}.", ""] if part.get("peer") else []
    lines += ["| error level | hydrolab: cheapest setting | time (s) | error | peer: cheapest "
              "setting | time (s) | error |", "|---|---|---|---|---|---|---|"]
    peer = {c["level"]: c for c in part.get("cheapest_peer", [])}
    for c in case["cheapest"]:
        q = peer.get(c["level"], {})
        lines.append(f"| ≤ {c['level']:.0e} | {c['setting']} | {c['time']:.4f} | "
                     f"{c['error']:.2e} | {q.get('setting', '—')} | {_fmt(q.get('time'), '.4f')} | "
                     f"{_fmt(q.get('error'), '.2e')} |")
    if part.get("best_vs_best"):
        rows = [f"| ≤ {b['level']:.0e} | — | — | no {b['missing']} setting reaches it in the "
                "sweep | — |" if "missing" in b else
                f"| ≤ {b['level']:.0e} | {b['ours']} ({b['ours_time']:.4f} s) | {b['peer']} "
                f"({b['peer_time']:.4f} s) | **{b['ratio']:.2f}** ({b.get('rounds', '—')}) | "
                f"{'met' if b['met'] else 'NOT met'} |" for b in part["best_vs_best"]]
        target = case["best_vs_best"][0].get("target", "—")
        lines += _table(f"Best against best (medians of alternating runs, at least {wp.DUEL} "
                        f"rounds and {wp.DUEL_SECONDS:g} s a side, at most {wp.DUEL_MAX}; ratio = "
                        f"peer / hydrolab (rounds); target ≥ {target}):",
                        ("level", "hydrolab", "peer", "ratio", "target"), rows)
    if part.get("same"):
        rows = [f"| {r['setting']} | {r['ours_time']:.4f} | {r['peer_time']:.4f} | "
                f"**{r['ratio']:.2f}** | {r['ours_error']:.4e}, {r['peer_error']:.4e} |"
                for r in part["same"]]
        lines += _table("Same discretisation, same solver (ratio = peer / hydrolab; the errors "
                        "agree):", ("setting", "hydrolab (s)", "peer (s)", "ratio", "errors"), rows)
    return lines


def _scaling_section(s) -> list[str]:
    lines = ["## Scaling (2D rollers plate, Q4, 101 steps)", "",
             "Each code in its own process, the codes alternating per size; medians over the "
             "rounds. End to end: mesh, assembly, initial state, factorization and 101 steps. "
             "Bound: the factor's bytes read twice (forward and backward substitution) at the "
             "measured read bandwidth.", "",
             "| code | unknowns | set-up | assembly | initial state | factorization | one step | "
             "end to end | factor nnz | step / bound | peak RSS (MiB) | solver |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for code, rows in s["rows"].items():
        for r in rows:
            if "failed" in r:
                lines.append(f"| {code} | {r['unknowns']} | failed: {r['failed'][:80]} |"
                             + " |" * 10)
                continue
            lines.append(f"| {code} | {r['unknowns']} | {r['setup']:.3f} | {r['assembly']:.3f} | "
                         f"{r['initial_state']:.3f} | {r['factorization']:.3f} | "
                         f"{r['one_step']:.4f} | {r['end_to_end']:.3f} | "
                         f"{_fmt(r['nnz_factors'])} | "
                         f"{_fmt(r.get('step_over_bound'), '.2f')} | {r['peak_rss_MiB']:.0f} | "
                         f"{_solver(r)} |")
    lines += ["", "scikit-fem peer / hydrolab (above 1: hydrolab faster):", "",
              "| unknowns | end to end, same solver | end to end, peer SuperLU | "
              "one step, same solver | assembly, same solver |", "|---|---|---|---|---|"]
    for r in s["ratios"]:
        lines.append(f"| {r['unknowns']} | {_fmt(r.get('peer_same_end_to_end'), '.2f')} | "
                     f"{_fmt(r.get('peer_superlu_end_to_end'), '.2f')} | "
                     f"{_fmt(r.get('peer_same_step'), '.2f')} | "
                     f"{_fmt(r.get('peer_same_assembly'), '.2f')} |")
    lines += _ngsolve_ratios(s["ratios"])
    lines += ["", "Fitted growth exponents of hydrolab (time ∝ unknowns^p): " +
              ", ".join(f"{k} {v:.2f}" for k, v in s["exponents"].items()), ""]
    for t in s["targets"]:
        lines.append(f"**Target** {t['what']}: measured **{t['value']:.2f}** "
                     f"({'met' if t['met'] else 'NOT met'}).")
        lines.append("")
    return lines


def _solver(row) -> str:
    return row["solver"] + (f" ({row['threading']})" if "threading" in row else "")


def _ngsolve_ratios(ratios) -> list[str]:
    """NGSolve / hydrolab end to end per size, per threading and at NGSolve's best."""
    rows = [f"| {r['unknowns']} | {r['hydrolab_solver']} | "
            f"{_fmt(r.get('ngsolve_serial_end_to_end'), '.2f')} | "
            f"{_fmt(r.get('ngsolve_threads_end_to_end'), '.2f')} | {r['ngsolve_best']} | "
            f"**{r['ngsolve_best_end_to_end']:.2f}** |" for r in ratios if "ngsolve_best" in r]
    if not rows:
        return []
    return _table("NGSolve / hydrolab, end to end (above 1: hydrolab faster; NGSolve with "
                  "PARDISO at every size):", ("unknowns", "hydrolab solver", "NGSolve serial",
                                              "NGSolve TaskManager", "NGSolve best",
                                              "at its best"), rows)


def _sections(r: dict) -> str:
    """", of which ..." : each part's share of the wall time (minutes), when recorded."""
    parts = r.get("section_s")
    if not parts:
        return ""
    return ", of which " + ", ".join(f"{name} {t / 60:.1f}" for name, t in parts.items())


def markdown(r: dict) -> str:
    m = r["machine"]
    lines = [f"# hydrolab benchmarks ({'quick' if r['quick'] else 'full'})", "",
             f"Machine: {m['cores']} cores, {m['threads']} threads for every code, read "
             f"bandwidth {m['read_GBps']:.1f} GB/s (a {m['probe_MiB']:.0f} MiB array, the largest "
             f"cache {m['cache_MiB']:.0f} MiB), dense {m['dense_GFlops']:.1f} GFlop/s. "
             f"Wall time {r['wall_time_s'] / 60:.1f} min{_sections(r)}.", "", QUOTE, ""]
    for name, case in r["work_precision"].items():
        lines += _wp_section(name, case)
    lines += _scaling_section(r["scaling"])
    lines += _ladder_section(r.get("ladder", {"skipped": "not in this run"}))
    lines += ["## Targets", "", "Every target of the project with what this run measured "
              "(ratios peer / hydrolab unless the row says otherwise; scenes: scikit-fem "
              "SuperLU / scikit-fem with hydrolab's solver / NGSolve; 2D plate: scikit-fem / "
              "NGSolve).", "", targets.table(r["targets"]), ""]
    return "\n".join(lines) + "\n"


def _child_json(cmd: list, env: dict, timeout: float, read=None) -> dict:
    """A child benchmark's result: the last line of its output as JSON (or ``read()`` after
    it ran), or {"skipped": why}."""
    import subprocess
    try:
        out = subprocess.run([sys.executable, *cmd], env=env, capture_output=True, text=True,
                             timeout=timeout, check=True)
        return read() if read else json.loads(out.stdout.strip().splitlines()[-1])
    except (subprocess.SubprocessError, OSError, json.JSONDecodeError, IndexError) as err:
        tail = getattr(err, "stderr", None) or str(err)
        return {"skipped": f"{type(err).__name__}: {str(tail)[-300:]}"}


def _scenes(args, env) -> dict:
    """The shipped scenes' grids against their peers (``scene_cost.py``, two rounds, or its
    quick mode), on the benchmark's threads; its own files are written beside ours."""
    cmd = [str(HERE / "scene_cost.py"), "--threads", str(args.threads), "--out", str(args.out)]
    cmd += ["--quick"] if args.quick else ["--repeat", "2"]
    stem = "scene_cost_quick" if args.quick else "scene_cost"
    return _child_json(cmd, env, 1800,
                       lambda: json.loads((Path(args.out) / f"{stem}.json").read_text()))


def _ladder(args, env) -> dict:
    """What the model ladder's rungs cost against the linear run (``ladder_cost.py``: two
    rounds, or its quick mode), 1D layers and the paper's plates, rung 2 included."""
    cmd = [str(HERE / "ladder_cost.py"), "--json", "--out", str(args.out)]
    cmd += ["--quick"] if args.quick else ["--repeat", "2"]
    return _child_json(cmd, env, 1800)


def _ladder_section(r: dict) -> list[str]:
    if "rows" not in r:
        return ["## The model ladder's cost", "", f"Not measured: {r.get('skipped')}", ""]
    rows = []
    for x in r["rows"]:
        if x["failed"]:
            rows.append(f"| {x['scene']} | {x['variant']} | no solution: {x['failed'].split(';')[0][:90]} | — | — | — |")
            continue
        its = "—" if x["variant"] == "linear" else f"{x['iters_mean']:.1f}, {x['iters_max']}"
        rows.append(f"| {x['scene']} | {x['variant']} | {its} | {1e3 * x['per_step']:.2f} | "
                    f"{x['ratio']:.2f} | {x['diff_c']:.1%}, {x['diff_u']:.1%} |")
    return _table(f"## The model ladder's cost\n\nEach rung against the linear run on the same mesh, "
                  f"time grid and solver (`ladder_cost.py`, medians of {r['repeat']} interleaved "
                  "rounds, end to end); the last column is the linear model's largest difference "
                  "from the variant (c, u; on the linear row, from rung 1).",
                  ("scene", "variant", "Newton its/step (mean, max)", "time/step (ms)",
                   "/ linear", "linear vs variant: c, u"), rows)


def _voila(args, env) -> dict:
    """A slider move in Voilà served to headless Chromium (``voila_latency.py``): full runs
    only, and only where Chromium is installed."""
    if args.quick:
        return {"skipped": "not measured in a quick run"}
    return _child_json([str(HERE / "voila_latency.py"), "12", "--json"], env, 900)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small sizes (about a minute)")
    parser.add_argument("--out", default=str(HERE / "results"), help="results folder")
    parser.add_argument("--threads", type=int, default=os.cpu_count() or 1,
                        help="threads for every code (default: all cores)")
    parser.add_argument("--one", nargs=2, metavar=("WHAT", "N"),
                        help=argparse.SUPPRESS)              # a scaling run in a subprocess
    args = parser.parse_args(argv)
    if args.one:
        print(json.dumps(scaling.one(args.one[0], int(args.one[1]))))
        return 0
    t0 = time.perf_counter()
    sections = {}
    if args.quick:                      # a quick run's duels: their five rounds only
        wp.DUEL_SECONDS = 0.0

    def timed(name, fn, *a):
        start = time.perf_counter()
        out = fn(*a)
        sections[name] = time.perf_counter() - start
        return out
    results = {"quick": args.quick, "machine": timed("machine", machine, args.quick, args.threads)}
    results["work_precision"] = {
        "layer_1d": timed("1D work–precision", wp.layer_1d, args.quick),
        "rollers_plate_2d": timed("2D work–precision", wp.rollers_2d, args.quick),
        "manufactured_2d": timed("manufactured 2D", wp.manufactured_2d, args.quick)}
    env = {**os.environ, **{v: str(args.threads) for v in THREAD_VARS}}
    results["scaling"] = timed("scaling", scaling.study, args.quick, results["machine"],
                               __file__, env)
    results["scenes"] = timed("scenes", _scenes, args, env)
    results["ladder"] = timed("ladder", _ladder, args, env)
    results["voila"] = timed("Voilà", _voila, args, env)
    results["wall_time_s"] = time.perf_counter() - t0
    results["section_s"] = sections
    results["targets"] = targets.summary(results)
    for path in write(results, Path(args.out), args.quick):
        print(f"wrote {path}")
    print(markdown(results))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
