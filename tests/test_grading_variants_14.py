"""Fair grading of notebook 14's Exercise 14.5 (Richardson's estimate of a run's error, checked
against the true error from Terzaghi's series), answer by answer, with the machinery of
``test_grading_variants.py``: the notebook's code cells run in this process, in order, in one
namespace; at the answer cell of 14.5 every variant replaces the solution region in a copy of the
namespace and is graded by the instructor's test cell (hidden checks included).  The run stops
after that test cell: nothing later is needed.

Right answers written differently get full marks: one that forms Richardson's extrapolated value
first, takes the series from ``analytic.traction_load`` and measures its two predictions from the
160-step run (NumPy booleans); one that loops over the times into plain lists.  Plausible wrong
answers lose points, each failed part saying what was checked: the difference divided by 2^p
instead of 2^p − 1, the order of backward Euler (1) for BDF2, the coarse run's error estimated
instead of the fine run's, the true error with the other sign, the true error of the other run,
and a wrong prediction.  The wrong ones are the notebook's own solution with one mistake each, so
they follow the solution as it changes.  A wrong estimate costs its own part only: the
effectivity is graded on the student's own estimate.  nbgrader's stub scores nothing, each part
saying why.
"""
import ast
import re

import pytest

import variants
from variants import grade
from unanswered import statements

STEM = "14_poroelastic_benchmarks"
EXERCISE = "ex-14-5"

pytestmark = pytest.mark.xdist_group(f"notebook-{STEM}")


def _cells():
    return variants.cells(STEM)


def _grade_id(cell) -> str:
    return cell.metadata.get("nbgrader", {}).get("grade_id", "")


def _cell(grade_id: str):
    return next(c for c in _cells() if _grade_id(c) == grade_id)


def _solution_region(source: str) -> str:
    """The text between the answer cell's solution markers."""
    lines = source.splitlines(True)
    start = next(k for k, line in enumerate(lines) if line.strip() == "### BEGIN SOLUTION")
    end = next(k for k, line in enumerate(lines) if line.strip() == "### END SOLUTION")
    return "".join(lines[start + 1:end])


SOLUTION = _solution_region(_cell(f"{EXERCISE}-solution").source)


def _one_mistake(old: str, new: str) -> str:
    """The solution with ``old`` (which must occur exactly once) replaced by ``new``."""
    assert SOLUTION.count(old) == 1, f"the solution no longer holds {old!r}: update this variant"
    return SOLUTION.replace(old, new)


_ESTIMATE = "(rich_u[80] - rich_u[40]) / (2**ex14_5_p - 1)"
_TRUE = 'ex14_5_true = terzaghi.exact(RICH_SCENE, rich_t)["u:top"] - rich_u[80]'

RIGHT = {
    "the extrapolated value first, the series by hand, the predictions measured": (
        "u_rich = rich_u[80] + (rich_u[80] - rich_u[40]) / 3          # Richardson's extrapolated value\n"
        "ex14_5_estimate = u_rich - rich_u[80]\n"
        "L_ = np.ptp(RICH_SCENE.problem.mesh.nodes)\n"
        "_, u_series = analytic.traction_load([L_], rich_t[rich_at], RICH_SCENE.problem.material, L_, terzaghi.TRACTION)\n"
        "ex14_5_effectivity = [ex14_5_estimate[k] / (u_series[0, j] - rich_u[80][k]) for j, k in enumerate(rich_at)]\n"
        "exact_ = terzaghi.exact(RICH_SCENE, rich_t)['u:top']\n"
        "second_ = ((rich_u[160] - rich_u[80]) / 3 / (exact_ - rich_u[160]))[rich_at]\n"
        "ex14_5_closer_early, _, ex14_5_closer_late = np.abs(second_ - 1) < np.abs(np.array(ex14_5_effectivity) - 1)\n"),
    "a loop over the times into plain lists": (
        "p = 2\n"
        "ex14_5_estimate = []\n"
        "for fine, coarse in zip(rich_u[80], rich_u[40]):\n"
        "    ex14_5_estimate.append((fine - coarse) / (2**p - 1))\n"
        "exact = terzaghi.exact(RICH_SCENE, rich_t)['u:top']\n"
        "ex14_5_effectivity = tuple(ex14_5_estimate[k] / (exact[k] - rich_u[80][k]) for k in rich_at)\n"
        "ex14_5_closer_early = False\n"
        "ex14_5_closer_late = True\n"),
}

#: {name: (the variant, the part it must lose)}
WRONG = {
    "divided by 2^p instead of 2^p - 1": (
        _one_mistake(_ESTIMATE, "(rich_u[80] - rich_u[40]) / 2**ex14_5_p"), "the estimated error"),
    "the order of backward Euler, 1, for BDF2": (
        _one_mistake("ex14_5_p = 2 ", "ex14_5_p = 1 "), "the estimated error"),
    "the coarse run's error estimated": (
        _one_mistake(_ESTIMATE, "(rich_u[80] - rich_u[40]) * 2**ex14_5_p / (2**ex14_5_p - 1)"), "the estimated error"),
    "the true error with the other sign": (
        _one_mistake(_TRUE, 'ex14_5_true = rich_u[80] - terzaghi.exact(RICH_SCENE, rich_t)["u:top"]'),
        "the effectivity index"),
    "the true error of the 40-step run": (
        _one_mistake(_TRUE, _TRUE.replace("rich_u[80]", "rich_u[40]")), "the effectivity index"),
    "every estimate taken to improve when the steps are halved": (
        _one_mistake("ex14_5_closer_early = False", "ex14_5_closer_early = True"), "the prediction at the early output"),
}
STUB = "raise NotImplementedError()\n"           # nbgrader's student version of the answer


def _grade() -> dict:
    """{(kind, name): (score, points, summary)} for the variants of 14.5; kind "right", "wrong",
    "stub" (nbgrader's student version) or "solution" (the notebook's own); graded on the
    set-up and section 7, where its runs are made (the gallery runs of sections 1-6 are the
    notebook's most expensive cells, and the exercise reads none of them)."""
    names = {"solution": ["the notebook's"], "stub": ["unanswered"], "right": list(RIGHT),
             "wrong": list(WRONG)}
    regions = {"solution": [SOLUTION], "stub": [STUB], "right": list(RIGHT.values()),
               "wrong": [region for region, _ in WRONG.values()]}
    out = grade(STEM, {EXERCISE: regions}, sections={7})
    return {(kind, names[kind][j]): v for (_, kind, j, *warned), v in out.items() if not warned}


_GRADED: dict = {}


@pytest.fixture
def graded(monkeypatch):
    """The variants graded once per test session."""
    monkeypatch.setenv("HYDROLAB_HEADLESS", "1")
    if not _GRADED:
        _GRADED.update(_grade())
    return _GRADED


def _failed(shown: str) -> list[str]:
    return [line.strip() for line in shown.splitlines() if line.strip().startswith("failed")]


@pytest.mark.parametrize("kind, name", [("solution", "the notebook's")] + [("right", n) for n in RIGHT]
                         + [("wrong", n) for n in WRONG], ids=lambda s: s.replace(" ", "-"))
def test_a_right_answer_gets_full_marks_and_a_wrong_one_loses_points_saying_why(graded, kind, name):
    score, points, shown = graded[kind, name]
    if kind in ("solution", "right"):
        assert score == points, shown
        assert not _failed(shown), shown
    else:
        assert score is not None and 0 <= score < points, shown
        failed = _failed(shown)
        assert failed and all(re.search(r"\): .+", line) for line in failed), shown


@pytest.mark.parametrize("name", list(WRONG), ids=lambda s: s.replace(" ", "-"))
def test_a_wrong_answer_loses_its_own_part_only(graded, name):
    """One mistake, one part: a wrong estimate does not cost the effectivity too (that part is
    graded on the student's own estimate), and a wrong true error does not cost the estimate."""
    score, points, shown = graded["wrong", name]
    part = WRONG[name][1]
    failed = _failed(shown)
    assert len(failed) == 1 and failed[0].startswith(f"failed  {part}"), shown
    lost = float(re.search(r"\((\d+(?:\.\d+)?) points?\)", failed[0]).group(1))
    assert score == points - lost, shown


def test_the_wrong_estimates_are_found_by_the_hidden_check_and_the_visible_ones_pass_them(graded):
    """2^p, p = 1 and the coarse run's error all give an array of the right shape, zero at t = 0:
    only the hidden comparison with the grader's own runs finds them."""
    for name, (_, part) in WRONG.items():
        if part == "the estimated error":
            shown = graded["wrong", name][2]
            assert "against the one made here from the same runs" in shown, shown


def test_nbgraders_stub_scores_nothing_and_every_part_says_why(graded):
    score, points, shown = graded["stub", "unanswered"]
    assert score == 0, shown
    failed = _failed(shown)
    assert len(failed) == 4 and all("NameError" in line for line in failed), shown
    assert "answer cell: NotImplementedError" in shown, shown


def test_every_check_of_the_test_cell_says_what_it_checked():
    """Each assert of 14.5's test cell, visible or hidden, carries a message."""
    tree = ast.parse(_cell(f"{EXERCISE}-test").source)
    asserts = [n for n in ast.walk(tree) if isinstance(n, ast.Assert)]
    assert len(asserts) >= 8 and all(a.msg is not None for a in asserts), \
        [ast.unparse(a) for a in asserts if a.msg is None]


def test_the_test_cell_is_scored_by_parts_that_sum_to_its_points():
    test = _cell(f"{EXERCISE}-test")
    parts = [float(p) for p in re.findall(r'checks\.part\(.*?,\s*([0-9.]+)\):', test.source)]
    assert test.metadata["nbgrader"]["points"] == 3 and sum(parts) == 3 and len(parts) == 4, parts


def test_no_cell_after_the_exercise_reads_a_name_its_answer_binds():
    """The student version's answer cell raises: what it binds exists only in the instructor's."""
    cells = _cells()
    k = next(k for k, c in enumerate(cells) if _grade_id(c) == f"{EXERCISE}-solution")
    bound = set().union(*(s.binds for s in statements(SOLUTION)))
    later = [(c.source.splitlines()[0], sorted(set().union(*(s.reads for s in statements(c.source))) & bound))
             for c in cells[k + 2:]]
    assert not [x for x in later if x[1]], later
