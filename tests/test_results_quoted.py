"""The benchmark figures the reference pages quote are the ones the benchmarks wrote: each
number of a results table that a page of ``docs/`` cites appears there as written."""
import re
from pathlib import Path

import pytest

from pages import flat

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results"


def _rows(name: str) -> list[list[str]]:
    lines = (RESULTS / name).read_text().splitlines()
    return [[c.strip() for c in line.strip("|").split("|")] for line in lines
            if line.startswith("|") and not line.startswith("|---")][1:]


def test_the_page_quotes_the_factor_reuse_benchmark():
    page = flat("conventions")
    rows = {(r[0].split(",")[0].split(" ")[0] + (" plate" if "plate" in r[0] else ""), r[1]): r
            for r in _rows("factor_reuse.md")}
    for key in (("Mandel", "qdldl"), ("Mandel", "pardiso"), ("Q4 plate", "pardiso"), ("Q4 plate", "qdldl")):
        r = rows[key]
        assert f"{r[2]} → {r[3]}" in page, key
        assert float(r[5]) == 0.0                                    # the same states
    assert "100467 unknowns" in page and "457 geometric BDF2 steps" in page


def test_the_page_quotes_the_memory_estimate_benchmark():
    page = flat("scenes")
    rows = {(r[0], r[1]): float(r[4]) for r in _rows("memory_estimate.md")}
    for n in ("10092", "100467"):
        u, g = rows[(n, "uniform")], rows[(n, "geometric")]
        assert f"{u:.2f} and {g:.2f} at {n}" in page.replace("of it at ", "at ")
        assert abs(u - 1) <= 0.25 and abs(g - 1) <= 0.25          # the target: within 25 %


def test_the_page_quotes_the_work_estimate_benchmark():
    """The range of measured / estimated the scenes page states covers every row the benchmark
    wrote, its ends attained, and the constants printed are the code's."""
    from hydrolab.io import workload
    page = flat("scenes")
    ratios = [float(r[4]) for r in _rows("work_estimate.md")]
    assert len(ratios) == 8
    assert f"{min(ratios):.2f}–{max(ratios):.1f} of the measured time" in page
    head = (RESULTS / "work_estimate.md").read_text()
    assert (f"PER_STEP = {workload.PER_STEP:g} s, PER_UNKNOWN_STEP = "
            f"{workload.PER_UNKNOWN_STEP:g} s, NEWTON = {workload.NEWTON:g}") in head


def test_the_page_quotes_the_plan_setup_benchmark():
    page = flat("architecture")
    rows = {r[0]: r[1:] for r in _rows("plan_setup.md")}
    b, n = rows["before"], rows["now"]
    assert f"set-up fell from {b[0]} ms to {n[0]} ms and its 40-step run from {b[1]} ms to {n[1]} ms" in page
    assert f"482403 unknowns sets up in {n[2]} s against {b[2]} s, with {n[3]} MB of peak memory against {b[3]}" in page
    assert "agree to 0.0e+00" in (RESULTS / "plan_setup.md").read_text()     # the same states
