"""``make mutate`` stays applicable: every mutation of ``tests/mutation/mutations.toml`` finds
its text exactly once in the current code, and the harness copies the whole project.

(Left out of the mutation runs themselves: on a mutated copy the mutated text is gone.)"""
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "mutation"))
import mutate  # noqa: E402


def test_every_mutation_applies_exactly_once_to_the_current_code():
    try:
        mutations = mutate.load()
    except SystemExit as err:                     # the harness's own message names the mutation
        pytest.fail(str(err))
    assert len(mutations) == len({m.id for m in mutations}) > 0
    for m in mutations:
        source = (mutate.ROOT / m.file).read_text()
        assert source.count(m.find) == 1 and m.find != m.replace, m.id


def test_the_mutation_runs_leave_out_this_check():
    assert "tests/test_mutations.py" in mutate.SKIP


def test_a_copy_holds_what_the_tests_read(tmp_path):
    """README.md, docs/, sweeps/, scenes/, notebooks/ and the root conftest are in a copy; the venv
    and the history are not."""
    work = mutate._workspace(tmp_path, 0)
    for name in ("README.md", "docs", "sweeps", "scenes", "notebooks", "conftest.py", "pyproject.toml",
                 "hydrolab", "tests"):
        assert (work / name).exists(), name
    assert not (work / ".git").exists() and not (work / ".venv").exists()


def test_the_testing_page_and_the_results_count_the_mutations_there_are():
    import re
    n = len(mutate.load())
    readme = (mutate.ROOT / "docs" / "testing.md").read_text()
    results = (HERE / "mutation" / "RESULTS.md").read_text()
    assert re.search(rf"one of {n} curated\s+mutations", readme)
    assert re.search(rf"{n} of {n} caught in the last run", readme)
    assert results.count(f"{n} of {n} mutations caught") == 1
    assert len(re.findall(r"^\| [a-z0-9-]+ \| .* \| \d+ \|$", results, re.M)) == n
    seconds = float(re.search(r"; (\d+) s wall time", results)[1])
    minutes = float(re.search(r"\((\d+(?:\.\d+)?) minutes on\s+2 cores, \d+ of \d+ caught", readme)[1])
    assert abs(minutes * 60 - seconds) <= 3            # the testing page quotes the last run
