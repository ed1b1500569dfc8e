"""Fair grading of notebook 14's Exercises 14.1-14.4, answer by answer, with the course's grader
of answer variants (``tests/variants.py``): each right answer written differently from the
solution gets full marks, and plausible wrong answers lose points, each failed part saying what
was checked.  (14.5 has its own file, ``test_grading_variants_14.py``.)

The notebook's cells run in this process, headless, in order, up to 14.4's test cell; only the
cells the four exercises need run: the set-up before section 1, the cell that sets the size and
load of Mandel's quarter (section 2) and the exercises' own cells.  The gallery's studies of
sections 1-5 (half a minute of runs) are read by no exercise.

14.1 (Table 1 as a Biot solid): right is the undrained Young's modulus route to ν_u and κ/S
written out, with a sympy number for B; wrong are the printed convention's M = −RT c0, the
constrained modulus taken for K, and the storage forgotten (c = D).  14.2 (the plate at 0+):
right is the undrained Lamé constants' plane strain compliance and the FE value picked by its
time; wrong are plane stress, the drained constants and the last output for the first.  14.3
(an error from an order): right is the factor (80/160)^2 and log2 of the ratio; wrong are the
order of backward Euler, the rate fitted against the step counts (its sign flipped) and the
80-step error given as the measured one.  14.4 (Poisson's ratio and the overshoot): right is a
NumPy bool and the specimen's numbers written out; wrong are the overshoot predicted to grow and
ν left at Table 1's.
"""
import re

import nbformat
import pytest

import variants
from variants import assert_fair, cases, grade, grade_id, one_mistake, solution

STEM = "14_poroelastic_benchmarks"
pytestmark = pytest.mark.xdist_group(f"notebook-{STEM}")

OTHERS = ("ex-14-1", "ex-14-2", "ex-14-3", "ex-14-4")
#: the first lines of the cells outside the exercises that they need, besides the set-up
NEEDED = ("A_M, B_M, F_M = ",)

_S = {key: solution(STEM, key)[0] for key in OTHERS}

ANSWERS = {
    "ex-14-1": {
        "right": ["K_u = mat.bulk + mat.RTc0                      # K + M, M = RT c0 (swelling)\n"
                  "ex14_1_B = sp.Float(mat.RTc0) / sp.Float(K_u)  # a sympy number\n"
                  "E_u = 9 * K_u * mat.mu / (3 * K_u + mat.mu)\n"
                  "ex14_1_nu_u = E_u / (2 * mat.mu) - 1\n"
                  "S = 1 / mat.RTc0 + 1 / (mat.lam + 2 * mat.mu)\n"
                  "ex14_1_c = (mat.D / mat.RTc0) / S               # κ/S with κ = D/M\n"],
        "wrong": [one_mistake(_S["ex-14-1"], ("M_ = mat.RTc0 ", "M_ = -mat.RTc0 ")),
                  one_mistake(_S["ex-14-1"], ("K_ = mat.lam + 2 * mat.mu / 3", "K_ = mat.lam + 2 * mat.mu")),
                  one_mistake(_S["ex-14-1"], ("ex14_1_c = mat.D * mat.oedometric / (mat.oedometric + M_)",
                                              "ex14_1_c = mat.D"))]},
    "ex-14-2": {
        "right": ["b = Biot.from_material(mat)\n"
                  "lam_u = b.lam + b.M                             # undrained Lamé constant (α = 1)\n"
                  "compliance = (lam_u + 2 * b.G) / (4 * b.G * (lam_u + b.G))   # plane strain, σ_xx = 0\n"
                  "ex14_2_settlement = compliance * (F_M / A_M) * B_M\n"
                  "run = measure.histories(measure.scene('mandel'))\n"
                  "ex14_2_fe = np.asarray(run['plate'])[np.asarray(run['t']) == 0][0]\n"],
        "wrong": [one_mistake(_S["ex-14-2"], ("-(1 - b_.nu_u**2) * sigma_", "-sigma_")),
                  one_mistake(_S["ex-14-2"], ("(1 - b_.nu_u**2) * sigma_ / b_.E_u",
                                              "(1 - b_.nu**2) * sigma_ / b_.E")),
                  one_mistake(_S["ex-14-2"], ('["plate"][0]', '["plate"][-1]'))]},
    "ex-14-3": {
        "right": ["e80 = benchmarks.errors('mandel', {'nx': 32}, 80)['c']\n"
                  "ex14_3_predicted = e80 * (80 / 160) ** 2\n"
                  "ex14_3_measured = benchmarks.errors('mandel', {'nx': 32}, 160)['c']\n"
                  "ex14_3_rate = np.log2(e80 / ex14_3_measured)\n"],
        "wrong": [one_mistake(_S["ex-14-3"], ("/ 2**2", "/ 2**1")),
                  one_mistake(_S["ex-14-3"], ("fit_rate([1 / 80, 1 / 160]", "fit_rate([80, 160]")),
                  one_mistake(_S["ex-14-3"], ("ex14_3_measured = ex14_3_errors[1]",
                                              "ex14_3_measured = ex14_3_errors[0]"))]},
    "ex-14-4": {
        "right": ["ex14_4_grows = np.bool_(False)\n"
                  "stiffer = Biot.from_material(Material(E=1.08e6, nu=0.3))\n"
                  "ex14_4_ratio = overshoot(Mandel(stiffer, 1e-3, 0.25e-3, 10.0)).ratio\n"],
        "wrong": [one_mistake(_S["ex-14-4"], ("ex14_4_grows = False", "ex14_4_grows = True")),
                  one_mistake(_S["ex-14-4"], ("Material(nu=0.3)", "mat"))]},
}

#: the points each wrong answer keeps (the parts it gets right)
WRONG_SCORES = {("ex-14-1", 0): 0.0, ("ex-14-1", 1): 0.75, ("ex-14-1", 2): 1.25,
                ("ex-14-2", 0): 1.5, ("ex-14-2", 1): 1.5, ("ex-14-2", 2): 1.5,
                ("ex-14-3", 0): 1.25, ("ex-14-3", 1): 1.5, ("ex-14-3", 2): 1.25,
                ("ex-14-4", 0): 1.0, ("ex-14-4", 1): 1.0}


def needed() -> list:
    """The code cells 14.1-14.4 need: the set-up before section 1, the cells named in
    ``NEEDED``, and the exercises' answer and test cells."""
    setup, keep = True, []
    for c in nbformat.read(variants.NOTEBOOKS / f"{STEM}.ipynb", as_version=4).cells:
        if c.cell_type == "markdown" and c.source.startswith("## "):
            setup = False
        elif c.cell_type == "code" and (setup or grade_id(c) or c.source.startswith(NEEDED)):
            keep.append(c)
    return keep


_GRADED: dict = {}


@pytest.fixture
def graded(monkeypatch):
    """The answers of 14.1-14.4 graded once per test session, on the cells they need."""
    monkeypatch.setenv("HYDROLAB_HEADLESS", "1")
    if not _GRADED:
        cells_needed = needed()
        _GRADED.update(grade(STEM, ANSWERS, code=cells_needed))
    return _GRADED


@pytest.mark.parametrize("stem, key, kind, j", [
    pytest.param(*case, id=f"{case[1]}-{case[2]}{case[3]}") for case in cases(STEM, ANSWERS)])
def test_a_right_answer_gets_full_marks_and_a_wrong_one_loses_points_saying_why(graded, stem, key, kind, j):
    assert_fair(graded[key, kind, j], kind)
    if kind == "right":                 # its answer cell runs through too (its print line included)
        assert "answer cell:" not in graded[key, kind, j][2], graded[key, kind, j][2]


@pytest.mark.parametrize("key, j", sorted(WRONG_SCORES), ids=lambda v: str(v))
def test_a_wrong_answer_loses_the_parts_it_gets_wrong_and_keeps_the_others(graded, key, j):
    score, _, shown = graded[key, "wrong", j]
    assert score == WRONG_SCORES[key, j], shown


def test_every_exercise_is_graded_by_parts_and_has_a_right_variant_and_two_wrong_ones():
    nb = nbformat.read(variants.NOTEBOOKS / f"{STEM}.ipynb", as_version=4)
    tests = [c for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade")]
    exercises = {grade_id(c).rsplit("-", 1)[0] for c in tests}
    assert exercises - {"ex-14-5"} == set(ANSWERS)       # 14.5: test_grading_variants_14.py
    assert all(len(v["right"]) >= 1 and len(v["wrong"]) >= 2 for v in ANSWERS.values())
    assert set(WRONG_SCORES) == {(k, j) for k, v in ANSWERS.items() for j in range(len(v["wrong"]))}
    for c in tests:
        parts = [float(p) for p in re.findall(r'checks\.part\(.*?,\s*([0-9.]+)\):', c.source)]
        assert "Checks(" in c.source and c.source.rstrip().endswith("checks.score()"), grade_id(c)
        assert abs(sum(parts) - c.metadata["nbgrader"]["points"]) < 1e-12, (grade_id(c), parts)


def test_every_assert_of_the_test_cells_says_what_it_checked():
    import ast
    nb = nbformat.read(variants.NOTEBOOKS / f"{STEM}.ipynb", as_version=4)
    for c in nb.cells:
        if grade_id(c).rsplit("-", 1)[0] in ANSWERS and c.metadata["nbgrader"].get("grade"):
            asserts = [n for n in ast.walk(ast.parse(c.source)) if isinstance(n, ast.Assert)]
            assert asserts and all(a.msg is not None for a in asserts), grade_id(c)
