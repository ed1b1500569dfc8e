"""The README's table of speed targets is the stored full benchmark's (benchmarks/results/
bench.json, written by `make bench`): the same targets in the same order, each measured figure
as the run measured it (to the two decimals quoted), and the same verdict."""
import json
import re
from pathlib import Path

import pytest

import pages

BENCH = Path(__file__).resolve().parents[1] / "benchmarks" / "results" / "bench.json"


def readme_rows() -> list[list[str]]:
    """The cells of each row of the README's table between its two markers."""
    text = pages.text("README")
    block = re.search(r"<!-- targets -->(.*?)<!-- /targets -->", text, re.S)
    assert block, "the README has no targets table between <!-- targets --> markers"
    rows = [line for line in block.group(1).strip().splitlines() if line.startswith("|")]
    return [[cell.strip() for cell in row.strip("|").split("|")] for row in rows[2:]]


def quoted(cell: str) -> list[float | None]:
    """The figures of a measured cell ("1.23 / — / 4.56")."""
    return [None if part.strip() == "—" else float(part) for part in cell.split("/")]


def test_the_readme_quotes_every_target_of_the_stored_run():
    stored = json.loads(BENCH.read_text())
    assert not stored["quick"], "bench.json must come from a full run (make bench)"
    rows = readme_rows()
    assert [r[0] for r in rows] == [t["work"] for t in stored["targets"]]
    for (work, target, measured, met), t in zip(rows, stored["targets"]):
        assert target == t["target"], work
        figures = quoted(measured)
        assert len(figures) == len(t["measured"]), work
        for got, want in zip(figures, t["measured"]):
            assert (got is None) == (want is None), work
            if want is not None:
                assert got == pytest.approx(want, abs=0.005 + 1e-12), work
        assert (met == "yes") == t["met"], work


def test_each_verdict_follows_from_its_figures():
    """A target's verdict is its figures against its threshold, recomputed here from the
    stored figures (not copied from the run's own verdict)."""
    stored = json.loads(BENCH.read_text())
    for t in stored["targets"]:
        sense, bound = re.search(r"([≥≤<])\s*([\d.]+)", t["target"]).groups()
        values = [v for v in t["measured"] if v is not None]
        holds = {"≥": lambda v: v >= float(bound), "≤": lambda v: v <= float(bound),
                 "<": lambda v: v < float(bound)}[sense]
        expect = bool(values) and all(holds(v) for v in values)
        if any(v is None for v in t["measured"]):            # a figure not measured: not met
            expect = False
        assert t["met"] == expect, t
