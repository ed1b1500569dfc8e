"""The suite across workers (pytest-xdist, ``--dist loadgroup``), with the course executed once.

* Each notebook is one unit of work: nbval's cells of ``notebooks/NAME.ipynb`` and the grading
  tests of NAME in ``tests/test_exercises.py`` share the xdist group ``notebook-NAME``, so they
  run on one worker, the cells first.  As nbval runs a cell, the outputs it received are kept
  (:func:`executed_notebook`): the grading tests hand that executed notebook to nbgrader
  instead of executing the course a second time.
* A test module whose tests share an expensive module-scoped set-up declares its own group
  (``pytestmark = pytest.mark.xdist_group(...)``), so the set-up is made once, not once per
  worker; every other test is scheduled on its own.
* Each worker's NumPy runs one thread: two workers on two cores, not four threads.
* A whole run (``make test``) prints its 20 slowest tests as the table of
  ``docs/testing.md`` and fails if its wall time is not within 2× of the total it states (``tests/durations.py``).
"""
from __future__ import annotations

import copy
import importlib.util
import os
import time
from collections import defaultdict
from pathlib import Path

import pytest

if os.environ.get("PYTEST_XDIST_WORKER"):                # before anything imports NumPy
    for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(_var, "1")

ROOT = Path(__file__).resolve().parent
_RUN = pytest.StashKey[dict]()          # {notebook path: {cell number: outputs}}


def notebook_group(path) -> str:
    return f"notebook-{Path(path).stem}"


def _is_cell(item) -> bool:
    return type(item).__name__ == "IPyNbCell"


def _durations_module():
    spec = importlib.util.spec_from_file_location("_durations", ROOT / "tests" / "durations.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


_CLOCK = {"start": 0.0, "deselected": 0, "tests": defaultdict(float)}   # the controller's


def pytest_configure(config):
    config.stash[_RUN] = {}
    # a plain -n (xdist's "load") would scatter a notebook's cells over the workers: run
    # them as --dist loadgroup (the workers rebuild their options from the command line, so
    # they learn it from the environment they are started with)
    if getattr(config.option, "dist", "no") == "load":
        config.option.dist = "loadgroup"
        os.environ["HYDROLAB_XDIST_LOADGROUP"] = "1"
    if os.environ.get("PYTEST_XDIST_WORKER") and os.environ.get("HYDROLAB_XDIST_LOADGROUP"):
        config.option.loadgroup = True


def pytest_sessionstart(session):
    _CLOCK["start"] = time.perf_counter()


def pytest_deselected(items):
    _CLOCK["deselected"] += len(items)


def pytest_runtest_logreport(report):
    if not os.environ.get("PYTEST_XDIST_WORKER"):     # the controller sums what workers report
        _CLOCK["tests"][report.nodeid] += report.duration


def _whole_run(config) -> bool:
    """Whether this session is ``make test``: the default test paths, nothing selected or
    deselected, across xdist workers, in the controller."""
    opt = config.option
    return (config.args_source is pytest.Config.ArgsSource.TESTPATHS
            and not os.environ.get("PYTEST_XDIST_WORKER")
            and bool(getattr(opt, "numprocesses", None)) and not opt.keyword
            and not opt.markexpr and not opt.collectonly and not opt.maxfail
            and _CLOCK["deselected"] == 0)


def pytest_sessionfinish(session, exitstatus):
    if exitstatus != 0 or not _whole_run(session.config):
        return
    measured = time.perf_counter() - _CLOCK["start"]
    durations = _durations_module()
    stated = durations.documented()["total"]
    _CLOCK["verdict"] = (measured, stated, durations.within_twice(stated, measured))
    if not _CLOCK["verdict"][2]:
        session.exitstatus = pytest.ExitCode.TESTS_FAILED


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    if "verdict" not in _CLOCK:
        return
    measured, stated, ok = _CLOCK["verdict"]
    durations = _durations_module()
    write = terminalreporter.write_line
    terminalreporter.section("the slowest tests, as the table of docs/testing.md")
    write(durations.table(_CLOCK["tests"], measured, len(_CLOCK["tests"])))
    if not ok:
        terminalreporter.section("docs/testing.md is out of date", red=True)
        write(f"this whole run took {measured:.0f} s of pytest; docs/testing.md states "
              f"{stated:.0f} s: more than 2x apart (allowed {stated / 2:.0f} to {2 * stated:.0f} s). "
              "Put the table above into docs/testing.md.", red=True)


def pytest_collection_modifyitems(config, items):
    """Each nbval cell joins its notebook's group; a notebook's cells run before its grading
    tests (within a group, xdist keeps the collection's order)."""
    for item in items:
        if _is_cell(item):
            item.add_marker(pytest.mark.xdist_group(notebook_group(item.path)))
    after = [it for it in items if not _is_cell(it) and _notebook_marked(it)]
    items[:] = [it for it in items if _is_cell(it) or not _notebook_marked(it)] + after


def _notebook_marked(item) -> bool:
    return any(str(m.args[0] if m.args else m.kwargs.get("name", "")).startswith("notebook-")
               for m in item.iter_markers("xdist_group"))


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_call(item):
    yield
    if _is_cell(item) and item.test_outputs is not None:
        item.config.stash[_RUN].setdefault(str(item.path.resolve()), {})[item.cell_num] = item.test_outputs


@pytest.fixture
def executed_notebook(request):
    """``executed_notebook(path)``: the notebook as nbval has run it in this session (every
    code cell with the outputs nbval received); None if this session runs none of its cells
    (then the caller executes it); an error if nbval was to run it but some cell did not run."""
    import nbformat

    def get(path):
        path = Path(path).resolve()
        planned = [it for it in request.session.items if _is_cell(it) and it.path.resolve() == path]
        if not planned:
            return None
        outputs = request.config.stash[_RUN].get(str(path), {})
        nb = nbformat.read(path, as_version=4)
        code = [c for c in nb.cells if c.cell_type == "code"]
        missing = sorted(set(range(len(code))) - set(outputs))
        if missing:
            pytest.fail(f"{path.name}: nbval did not run the code cells {missing} in this session")
        for k, cell in enumerate(code):
            cell.outputs = copy.deepcopy(outputs[k])
            cell.execution_count = k + 1
        return nb
    return get
