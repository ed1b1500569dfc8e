"""Grading answer variants of a notebook's exercises with the instructor's own test cells.

The notebook's code cells run in this process, in order, in one namespace; at the answer cell
of an exercise being graded, each variant (the text of the cell's solution regions) replaces
the regions in a copy of the namespace, the answer cell and then the exercise's test cell run,
and the test cell's score (the :class:`hydrolab.course.checks.Checks` total its last line
returns) and its printed summary are recorded; then the instructor's answer goes on.  The run
stops after the last exercise graded.  ``sections`` limits the run to the set-up before the
first numbered section and to the named sections (a notebook whose expensive cells the
exercises do not read).

>>> solution_regions("x = 1\\n### BEGIN SOLUTION\\ny = 2\\n### END SOLUTION\\n")
['y = 2\\n']
"""
from __future__ import annotations

import ast
import contextlib
import io
import os
import re
import textwrap
import warnings
from pathlib import Path

import nbformat

from hydrolab.course.widgets import HEADLESS      # what the course's slider cells read

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"
BEGIN, END = "### BEGIN SOLUTION", "### END SOLUTION"
#: a numbered section's heading: "## 2. ...", "## 2 · ...", "## 2 The ..."
SECTION = re.compile(r"^## (\d+)[a-z]?(?:\.|\s)")


def cells(stem: str, sections=None) -> list:
    """The code cells of notebook ``stem``; with ``sections`` (numbers), only the set-up before
    section 1 and the cells of those sections."""
    keep, out = True, []
    for c in nbformat.read(NOTEBOOKS / f"{stem}.ipynb", as_version=4).cells:
        if c.cell_type == "markdown" and sections is not None and c.source.startswith("## "):
            m = SECTION.match(c.source)
            keep = bool(m) and int(m[1]) in sections
        elif c.cell_type == "code" and keep:
            out.append(c)
    return out


def grade_id(cell) -> str:
    return cell.metadata.get("nbgrader", {}).get("grade_id", "")


def solution_regions(source: str) -> list[str]:
    """The text of each solution region of a cell, dedented."""
    lines, out, k = source.splitlines(True), [], 0
    while k < len(lines):
        if lines[k].strip() == BEGIN:
            end = next(j for j in range(k, len(lines)) if lines[j].strip() == END)
            out.append(textwrap.dedent("".join(lines[k + 1:end])))
            k = end
        k += 1
    return out


def solution(stem: str, exercise: str) -> list[str]:
    """The instructor's solution regions of ``exercise`` ("ex-04-2")."""
    return solution_regions(next(c.source for c in cells(stem) if grade_id(c) == f"{exercise}-solution"))


def one_mistake(region: str, *edits: tuple[str, str]) -> str:
    """``region`` with each (old, new) replaced; each old must occur exactly once, so a variant
    made this way follows the solution as it changes, or fails loudly."""
    for old, new in edits:
        assert region.count(old) == 1, f"the solution no longer holds {old!r} once: update the variant"
        region = region.replace(old, new)
    return region


def with_regions(source: str, regions) -> str:
    """``source`` with its solution regions replaced by ``regions`` (a string for one region),
    each indented as its markers are."""
    regions = [regions] if isinstance(regions, str) else list(regions)
    lines, out, k = source.splitlines(True), [], 0
    while k < len(lines):
        if lines[k].strip() != BEGIN:
            out.append(lines[k])
            k += 1
            continue
        indent = lines[k][: len(lines[k]) - len(lines[k].lstrip())]
        out.append(textwrap.indent(regions.pop(0), indent))
        k = next(j for j in range(k, len(lines)) if lines[j].strip() == END) + 1
    assert not regions, "more regions than the cell has"
    return "".join(out)


def run(source: str, namespace: dict):
    """Execute a cell (its IPython magics left out); returns the value of its last expression."""
    source = "".join(line for line in source.splitlines(True) if not line.lstrip().startswith("%"))
    tree = ast.parse(source)
    last = tree.body.pop() if tree.body and isinstance(tree.body[-1], ast.Expr) else None
    exec(compile(tree, "<cell>", "exec"), namespace)
    if last is not None:
        return eval(compile(ast.Expression(last.value), "<cell>", "eval"), namespace)
    return None


def grade(stem: str, answers: dict, sections=None, code=None) -> dict:
    """{(exercise, kind, j): (score, points, summary)} for ``answers`` {exercise: {kind: [the
    regions of variant j, ...]}} (kinds "right" and "wrong"), graded by the notebook's test
    cells; (exercise, kind, j, "warned") holds the warnings the checks recorded.  ``code``, if
    given, is the list of cells to run instead of :func:`cells` ``(stem, sections)`` (the cells
    an exercise needs, picked by the caller).  The cells run headless (``HYDROLAB_HEADLESS=1``,
    as nbgrader runs them); the environment is restored after, so that a Voila server started
    later in the process opens its widgets."""
    saved = os.environ.get(HEADLESS)
    os.environ[HEADLESS] = "1"
    try:
        return _grade(stem, answers, cells(stem, sections) if code is None else list(code))
    finally:
        if saved is None:
            os.environ.pop(HEADLESS, None)
        else:
            os.environ[HEADLESS] = saved


def _grade(stem: str, answers: dict, code: list) -> dict:
    namespace = {"__name__": "__main__", "display": lambda *a, **k: None}
    out: dict = {}
    for k, cell in enumerate(code):
        key = grade_id(cell).rsplit("-", 1)[0]
        if cell.metadata.get("nbgrader", {}).get("solution") and key in answers:
            test = next(c for c in code[k + 1:] if c.metadata.get("nbgrader", {}).get("grade"))
            for kind, variants in answers[key].items():
                for j, regions in enumerate(variants):
                    trial, shown = dict(namespace), io.StringIO()
                    with contextlib.redirect_stdout(shown):
                        try:
                            run(with_regions(cell.source, regions), trial)
                        except Exception as e:             # the answer cell itself fails
                            print(f"answer cell: {type(e).__name__}: {e}")
                        score = run(test.source, trial)
                    out[key, kind, j] = (score, test.metadata["nbgrader"]["points"], shown.getvalue())
                    out[key, kind, j, "warned"] = trial["checks"].warnings if "checks" in trial else []
        if {k_[0] for k_ in out} >= set(answers):
            break                                   # every exercise graded: the rest is not needed
        with contextlib.redirect_stdout(io.StringIO()), warnings.catch_warnings():
            warnings.simplefilter("ignore")             # the notebook's own, shown where it runs
            run(cell.source, namespace)
    missing = set(answers) - {k_[0] for k_ in out}
    assert not missing, f"no answer cell graded for {sorted(missing)} in {stem}"
    return out


def assert_fair(result, kind: str) -> None:
    """A right variant gets full marks with no failed part; a wrong one loses points, and each
    failed part says what was checked and why it failed."""
    score, points, shown = result
    if kind == "right":
        assert score == points and "failed" not in shown, shown
    else:
        assert score is not None and 0 <= score < points, shown
        failed = [line for line in shown.splitlines() if line.strip().startswith("failed")]
        assert failed and all(re.search(r"\): .+", line) for line in failed), shown


def cases(stem: str, answers: dict) -> list[tuple]:
    """(stem, exercise, kind, j) for every variant, for ``pytest.mark.parametrize``."""
    return [(stem, key, kind, j) for key, kinds in answers.items()
            for kind, variants in kinds.items() for j in range(len(variants))]
