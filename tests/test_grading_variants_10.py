"""Fair grading of notebook 10's exercises of Section 2 (the cheapest setting for an error level,
halving Δt predicted and measured, the work one more digit costs), answer by answer, with the
shared grader ``tests/variants.py``: the notebook's set-up and Section 2 run in this process; at
each answer cell every variant replaces the solution regions in a copy of the namespace and is
graded by the instructor's test cell, hidden checks included.  Exercise 10.4 (Section 3) has its
variants in ``tests/test_grading_variants.py``; Section 3 and the appendix are not run here.

Right answers written differently get full marks: a loop keeping the best row and a sort by time
for 10.1; sympy integers and the error from the squared norms of the last state of a listed run for
10.2; exact sympy powers and the rows looked up level by level for 10.3.  Plausible wrong answers
lose points, each failed part saying what was checked; they are the notebook's solution with one
mistake each, so they follow it as it changes, and each one's expected score is written beside it.
"""
from pathlib import Path

import nbformat
import pytest

from variants import NOTEBOOKS, assert_fair, cases, grade, one_mistake, solution

STEM = "10_speed_vs_error"
SECTIONS = {2}

pytestmark = pytest.mark.xdist_group(f"notebook-{STEM}")

S1_RULE, S1_SETTING = solution(STEM, "ex-10-1")
S2_PREDICTED, S2_ERROR = solution(STEM, "ex-10-2")
S3 = solution(STEM, "ex-10-3")[0]

RIGHT = {
    "ex-10-1": [[
        "best = None\n"
        "for r in rows:\n"
        "    if r['error'] <= level and (best is None or r['time'] < best['time']):\n"
        "        best = r\n"
        "return best\n",
        "ex10_1_setting = next(r['setting'] for r in sorted(WP['layer_1d']['rows'], key=lambda r: r['time'])\n"
        "                      if r['error'] <= 3e-5)\n"]],
    "ex-10-2": [[
        "ex10_2_predicted = {'backward-euler': sym.Integer(2), 'bdf2': sym.Integer(2)**2}\n",
        "t, state = list(integrate(ex10_2_problem, np.linspace(0.0, ex10_2_t_end, n_steps + 1), scheme))[-1]\n"
        "\n"
        "def exact(x):\n"
        "    x = np.asarray(x)\n"
        "    return analytic.concentration_load(x.ravel(), [t], ex10_2_mat, ex10_2_L, ex10_2_cb)[0].reshape(x.shape)\n"
        "\n"
        "return float(np.sqrt(l2_error(ex10_2_problem, state.c, exact)**2 / l2_norm(ex10_2_problem, exact)**2))\n"]],
    "ex-10-3": [
        "ten = sym.Integer(10)\n"
        "ex10_3_factor = {'line2 backward-euler': ten**(sym.Rational(1, 2) + 1),\n"
        "                 'line3 bdf2': ten**(sym.Rational(1, 3) + sym.Rational(1, 2))}\n"
        "ex10_3_ratio_1e6 = sym.simplify((ex10_3_factor['line2 backward-euler'] / ex10_3_factor['line3 bdf2'])**3)\n"
        "lo, hi = (parse(next(r['setting'] for r in WP['layer_1d']['cheapest'] if r['level'] == lv))\n"
        "          for lv in (1e-4, 1e-5))\n"
        "ex10_3_measured = (hi['n'] * hi['steps']) / (lo['n'] * lo['steps'])\n"],
}

#: {exercise: [(the mistake, its regions, the score it must get)]}
WRONG = {
    "ex-10-1": [
        ("the most accurate row, not the quickest",
         [one_mistake(S1_RULE, ('key=lambda r: r["time"]', 'key=lambda r: r["error"]')), S1_SETTING], 0.0),
        ("no None when no row reaches the level",
         [one_mistake(S1_RULE, (" if reached else None", "")), S1_SETTING], 0.5),
        ("the setting read at the table's level 3e-4", [S1_RULE, one_mistake(S1_SETTING, ("3e-5)", "3e-4)"))], 0.5)],
    "ex-10-2": [
        ("the orders predicted, not the factors",
         [one_mistake(S2_PREDICTED, ("2.0**1", "1.0"), ("2.0**2", "2.0")), S2_ERROR], 1.5),
        ("the absolute error, not the relative one",
         [S2_PREDICTED, one_mistake(S2_ERROR, (" / l2_norm(ex10_2_problem, exact)", ""))], 1.0),
        ("the scheme argument ignored: always backward Euler",
         [S2_PREDICTED, one_mistake(S2_ERROR, ("n_steps + 1), scheme)", 'n_steps + 1), "backward-euler")'))], 0.5)],
    "ex-10-3": [
        ("order p in h, not p + 1",
         one_mistake(S3, ("10**(1 / 2 + 1 / 1)", "10**(1 / 1 + 1 / 1)"), ("10**(1 / 3 + 1 / 2)", "10**(1 / 2 + 1 / 2)")),
         0.5),
        ("the ratio for one digit, not three", one_mistake(S3, ('["line3 bdf2"])**3', '["line3 bdf2"])')), 1.5),
        ("the measured ratio inverted", one_mistake(S3, ("work[1e-5] / work[1e-4]", "work[1e-4] / work[1e-5]")), 1.5)],
}

ANSWERS_10 = {key: {"right": RIGHT[key], "wrong": [regions for _, regions, _ in WRONG[key]]} for key in RIGHT}

#: exercises of the notebook whose variants live in another module
ELSEWHERE = {"ex-10-4": Path(__file__).parent / "test_grading_variants.py"}

_GRADED: dict = {}


@pytest.fixture
def graded(monkeypatch):
    """The answers of notebook 10 graded once per test session, headless, on one BLAS thread."""
    monkeypatch.setenv("HYDROLAB_HEADLESS", "1")
    if not _GRADED:
        from threadpoolctl import threadpool_limits
        with threadpool_limits(1):
            _GRADED.update(grade(STEM, ANSWERS_10, sections=SECTIONS))
    return _GRADED


@pytest.mark.parametrize("stem, key, kind, j", [
    pytest.param(*case, id=f"{case[1]}-{case[2]}{case[3]}") for case in cases(STEM, ANSWERS_10)])
def test_a_right_answer_gets_full_marks_and_a_wrong_one_loses_points_saying_why(graded, stem, key, kind, j):
    assert_fair(graded[key, kind, j], kind)


@pytest.mark.parametrize("key, j", [pytest.param(key, j, id=f"{key}-{name}")
                                    for key, wrong in WRONG.items() for j, (name, _, _) in enumerate(wrong)])
def test_each_wrong_answer_loses_the_parts_it_gets_wrong_and_keeps_the_others(graded, key, j):
    score, points, shown = graded[key, "wrong", j]
    assert score == WRONG[key][j][2], shown


def test_every_exercise_of_10_has_a_right_variant_and_two_wrong_ones():
    nb = nbformat.read(NOTEBOOKS / f"{STEM}.ipynb", as_version=4)
    graded_cells = [c for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade")]
    assert {c.metadata["nbgrader"]["grade_id"].rsplit("-", 1)[0] for c in graded_cells} == set(ANSWERS_10) | set(ELSEWHERE)
    assert all("Checks(" in c.source and c.source.rstrip().endswith("checks.score()") for c in graded_cells)
    assert all(len(v["right"]) >= 1 and len(v["wrong"]) >= 2 for v in ANSWERS_10.values())
    assert all(f'"{key}"' in path.read_text() for key, path in ELSEWHERE.items())
