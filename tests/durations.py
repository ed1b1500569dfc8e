"""Where the suite's time goes: the testing page's table of the 20 slowest tests and the total of a
whole ``make test`` run, read back, and the check a whole run makes of that total.

A whole run (``make test``: the default test paths, no selection, across xdist workers) ends by
printing its own 20 slowest tests as the table of ``docs/testing.md``, and fails if its wall time is not
within 2× of the total that page documents (``conftest.py``): a page that has gone stale by
more than that says so.  Set-up, call and tear-down of a test are counted together.
"""
from __future__ import annotations

import re
from pathlib import Path

PAGE = Path(__file__).resolve().parents[1] / "docs" / "testing.md"
BEGIN, END = "<!-- slowest tests -->", "<!-- /slowest tests -->"
SLOWEST = 20
_ROW = re.compile(r"^\| *(\d+(?:\.\d+)?) *\| *`([^`]+)` *\|$")
_TOTAL = re.compile(r"whole run took \*\*(\d+(?:\.\d+)?) s\*\*")
_SUM = re.compile(r"these 20 take \*\*(\d+(?:\.\d+)?) s\*\*")


def _block(text: str) -> str:
    if BEGIN not in text or END not in text:
        raise ValueError(f"docs/testing.md: no table of the slowest tests between {BEGIN} and {END}")
    return text[text.index(BEGIN) + len(BEGIN):text.index(END)]


def documented(text: str | None = None) -> dict:
    """The page's figures: ``rows`` [(seconds, node id)], ``sum`` of them and ``total``, the
    wall time (s) of the whole run, as written."""
    block = _block(PAGE.read_text() if text is None else text)
    rows = [(float(m[1]), m[2]) for m in map(_ROW.match, block.splitlines()) if m]
    total, total_20 = _TOTAL.search(block), _SUM.search(block)
    if total is None or total_20 is None:
        raise ValueError("docs/testing.md: the slowest tests' table states no total")
    return {"rows": rows, "sum": float(total_20[1]), "total": float(total[1])}


def within_twice(documented_s: float, measured_s: float) -> bool:
    """Whether two durations (s) are within a factor 2 of each other."""
    return documented_s > 0 and measured_s > 0 and 0.5 <= measured_s / documented_s <= 2.0


def table(durations: dict[str, float], total: float, n_tests: int) -> str:
    """The page's block for a run: its ``SLOWEST`` slowest of ``durations`` {node id: s}."""
    slow = sorted(durations.items(), key=lambda kv: -kv[1])[:SLOWEST]
    lines = [BEGIN, "| s | test |", "|--:|---|"]
    lines += [f"| {s:.1f} | `{node}` |" for node, s in slow]
    lines += ["", f"On 2 cores these 20 take **{sum(round(s, 1) for _, s in slow):.1f} s** of the "
              f"workers' time; the whole run took **{total:.0f} s** of pytest ({n_tests} tests).",
              END]
    return "\n".join(lines)
