"""The testing page's table of the slowest tests is a real table of this suite: 20 tests that exist,
slowest first, adding up to the sum it states, with a whole-run total the check of a whole run
(conftest.py) can compare with; the 2x rule itself is held here on numbers."""
import ast
import re
from pathlib import Path

import nbformat
import pytest

import durations

ROOT = Path(__file__).resolve().parents[1]


def test_the_readme_lists_twenty_tests_of_this_suite_slowest_first():
    doc = durations.documented()
    rows = doc["rows"]
    assert len(rows) == durations.SLOWEST
    seconds = [s for s, _ in rows]
    assert seconds == sorted(seconds, reverse=True)
    assert abs(sum(seconds) - doc["sum"]) <= 0.05 * len(rows)          # rounded to 0.1 s each
    assert doc["total"] >= max(seconds)                  # the run outlasts its slowest test
    for _, node in rows:
        assert _exists(node), f"docs/testing.md lists {node!r}, which is not a test of this suite"


def _exists(node: str) -> bool:
    path, _, name = node.partition("::")
    file = ROOT / path
    if not file.is_file():
        return False
    if file.suffix == ".ipynb":                          # nbval: "Cell k", k among the code cells
        k = re.fullmatch(r"Cell (\d+)", name)
        code = [c for c in nbformat.read(file, 4).cells if c.cell_type == "code"]
        return k is not None and int(k[1]) < len(code)
    function = name.split("[")[0]
    tree = ast.parse(file.read_text())
    return any(isinstance(f, ast.FunctionDef) and f.name == function for f in ast.walk(tree))


@pytest.mark.parametrize("stated, measured, ok", [
    (500.0, 500.0, True), (500.0, 999.0, True), (500.0, 251.0, True),
    (500.0, 1001.0, False), (500.0, 249.0, False), (0.0, 10.0, False)])
def test_a_whole_run_passes_only_within_twice_the_stated_total(stated, measured, ok):
    assert durations.within_twice(stated, measured) is ok


def test_the_table_a_run_prints_reads_back_as_the_readme_is_read():
    times = {f"tests/test_x.py::test_{k}": float(k) for k in range(30)}
    block = durations.table(times, 612.4, 30)
    doc = durations.documented(f"text\n{block}\nmore")
    assert [node for _, node in doc["rows"]] == [f"tests/test_x.py::test_{k}" for k in range(29, 9, -1)]
    assert doc["sum"] == sum(range(10, 30)) and doc["total"] == 612.0
