"""Fair grading of notebook 01's exercises (1.1-1.4), answer by answer, with the shared grader of
``tests/variants.py``: the notebook's code cells run in this process, in order; at each answer cell
every variant replaces the solution regions in a copy of the namespace and is graded by the
instructor's own test cell, hidden checks included.

Right answers written differently get full marks: sympy numbers for 1.1; the stress from a strain
of nine independent components for 1.2, and the law typed as nested lists; a Schur complement in
symbols of the student's own for 1.3; the swelling sign H = -RT, a Jacobian of the gradient and
``solveset`` for 1.4.  Plausible wrong answers lose points, each failed part saying what was
checked: the rule without its 1/2, the inverted ratio, c̄/c0 for c/c0 (1.1); the shear factor 2
forgotten, every entry halved, the coupling with the other sign (1.2); plane strain instead of
plane stress, the chemical term's sign, G for 2G, the ion content without ε_zz (1.3); the
column's modulus in the prediction, the free 3D body's Hessian, the value in kmol/m³ (1.4).  The
wrong ones are the notebook's own solution with one mistake each, so they follow it as it changes.

Only the set-up and Sections 2-6 run: Section 1's swelling-front run (the notebook's most
expensive cell) is read by no exercise.  The notebook's headings are "## 2 · ...", so the section
pattern of ``variants`` is widened for this module's grading only.
"""

import pytest

import variants
from variants import assert_fair, cases, grade, one_mistake, solution

STEM = "01_constitutive"
SECTIONS = {2, 3, 4, 5, 6}          # 1.1 is in §5, 1.2-1.4 in §6; §3-§4 define c0, c, R, Tk
pytestmark = pytest.mark.xdist_group(f"notebook-{STEM}")

[S1] = solution(STEM, "ex-01-1")
[S2] = solution(STEM, "ex-01-2")
[S3] = solution(STEM, "ex-01-3")
[S4] = solution(STEM, "ex-01-4")

RIGHT = {
    "ex-01-1": {
        "sympy numbers": [
            "r = sp.Rational(1, 2)\n"
            "ex1_1_predicted = r / 2\n"
            "ex1_1_measured = r / sp.log(1 + r) - 1\n"],
        "numpy, the ratio written from its parts": [
            "c0_, c_ = 159.0, 79.5\n"
            "linear, exact = c_ / c0_, np.log(1 + c_ / c0_)\n"
            "ex1_1_predicted = np.float64(c_ / (2 * c0_))\n"
            "ex1_1_measured = linear / exact - 1\n"],
    },
    "ex-01-2": {
        "nine independent strain components": [
            "full = sp.Matrix(3, 3, lambda i, j: sp.Symbol(f'eps_{i}{j}', real=True))\n"
            "sym = {e11: full[0, 0], e22: full[1, 1], e33: full[2, 2], e12: (full[0, 1] + full[1, 0]) / 2,\n"
            "       e23: (full[1, 2] + full[2, 1]) / 2, e13: (full[0, 2] + full[2, 0]) / 2}\n"
            "A9 = A_3d.subs(sym, simultaneous=True)\n"
            "back = {full[i, j]: v for i, row in enumerate([[e11, e12, e13], [e12, e22, e23], [e13, e23, e33]])\n"
            "        for j, v in enumerate(row)}\n"
            "ex1_2_sigma = sp.Matrix(3, 3, lambda i, j: sp.diff(A9, full[i, j]).subs(back))\n"],
        "the law typed as nested lists": [
            "tr = e11 + e22 + e33\n"
            "ex1_2_sigma = [[lam * tr + 2 * G * e11 + H * c, 2 * G * e12, 2 * G * e13],\n"
            "               [2 * G * e12, lam * tr + 2 * G * e22 + H * c, 2 * G * e23],\n"
            "               [2 * G * e13, 2 * G * e23, lam * tr + 2 * G * e33 + H * c]]\n"],
    },
    "ex-01-3": {
        "a Schur complement in symbols of one's own": [
            "l_, g_, x_, r_, t_, k_ = sp.symbols('lambda G chi R T c_0')      # no assumptions\n"
            "D3 = l_ * sp.ones(3, 3) + 2 * g_ * sp.eye(3)                     # normal stresses per normal strain\n"
            "b = x_ * r_ * t_ * sp.ones(3, 1)                                 # per unit c\n"
            "ex1_3_lam_star = sp.simplify(D3[0, 1] - D3[0, 2] * D3[2, 1] / D3[2, 2])\n"
            "ex1_3_beta = sp.simplify((b[0] - D3[0, 2] * b[2] / D3[2, 2]) / (x_ * r_ * t_))\n"
            "ex1_3_capacity = sp.simplify(1 - k_ * b[2] / D3[2, 2])           # c + c0 eps_zz per c\n"],
    },
    "ex-01-4": {
        "the swelling sign, a Jacobian of the gradient, solveset": [
            "v = (e11, e22, e12, c)\n"
            "energy = A_3d.subs({e33: 0, e13: 0, e23: 0, H: -R * Tk, s: R * Tk / c0})\n"
            "hess = sp.Matrix([sp.diff(energy, q) for q in v]).jacobian(v)\n"
            "roots = sp.solveset(hess.det(), c0, domain=sp.S.Reals)\n"
            "ex1_4_c0_convexity = next(iter(roots))\n"
            "f = sp.lambdify((lam, G, R, Tk), ex1_4_c0_convexity)\n"
            "ex1_4_c0_value = f(mat.lam, mat.mu, mat.R, mat.T)\n"
            "ex1_4_c0_predicted = mat.c0 / (1 - Material(convention='printed').storage(mat.lam + mat.mu))\n"],
    },
}

#: {exercise: {mistake: (the variant's regions, the parts it must fail)}}
WRONG = {
    "ex-01-1": {
        "the rule taken as c/c0": (
            [one_mistake(S1, ("ex1_1_r / 2 ", "ex1_1_r "))], ["the predicted error"]),
        "the inverted ratio, exact/linear - 1": (
            [one_mistake(S1, ("ex1_1_r / math.log1p(ex1_1_r) - 1.0", "math.log1p(ex1_1_r) / ex1_1_r - 1.0"))],
            ["the exact error"]),
        "c̄/c0 taken for c/c0": (
            [one_mistake(S1, ("ex1_1_r = 0.5 ", "ex1_1_r = 1.5 "))], ["the predicted error", "the exact error"]),
    },
    "ex-01-2": {
        "the shear factor 2 forgotten": (
            [one_mistake(S2, ("/ (1 if i == j else 2)", ""))], ["the shear stresses"]),
        "every entry halved": (
            [one_mistake(S2, ("/ (1 if i == j else 2)", "/ 2"))], ["the normal stresses"]),
        "the coupling with the other sign": (
            [one_mistake(S2, ("sp.diff(A_3d, ", "sp.diff(A_3d.subs(H, -H), "))], ["the normal stresses"]),
    },
    "ex-01-3": {
        "plane strain instead of plane stress": (
            [one_mistake(S3, ("ex1_3_ezz_sol = sp.solve(ex1_3_normal(ex1_3_ezz, ex1_3_ev), ex1_3_ezz)[0]",
                              "ex1_3_ezz_sol = 0"))], ["λ*", "β", "the capacity κ"]),
        "the chemical term with the other sign": (
            [one_mistake(S3, ("+ ex1_3_chi * R * Tk * c", "- ex1_3_chi * R * Tk * c"))], ["β", "the capacity κ"]),
        "G for 2G in the normal stress": (
            [one_mistake(S3, ("2 * G * e_ii", "G * e_ii"))], ["λ*", "β", "the capacity κ"]),
        "the ion content without ε_zz": (
            [one_mistake(S3, ("c0 * ex1_3_ev.subs(ex1_3_ezz, ex1_3_ezz_sol)", "c0 * (ex1_3_exx + ex1_3_eyy)"))],
            ["the capacity κ"]),
    },
    "ex-01-4": {
        "the 1D column's modulus in the prediction": (
            [one_mistake(S4, ("(mat.lam + mat.mu) / mat.RT", "(mat.lam + 2 * mat.mu) / mat.RT"))],
            ["the predicted c0"]),
        "the free 3D body's Hessian": (
            [one_mistake(S4, ("A_3d.subs({e33: 0, e13: 0, e23: 0, H: R * Tk, s: R * Tk / c0})",
                              "A_3d.subs({H: R * Tk, s: R * Tk / c0})"),
                         ("(e11, e22, e12, c)", "(e11, e22, e33, e12, e23, e13, c)"))],
            ["the bound as an expression", "its value for Table 1"]),
        "the value in kmol/m³": (
            [one_mistake(S4, ("R: mat.R, Tk: mat.T}))", "R: mat.R, Tk: mat.T})) / 1e3"))], ["its value for Table 1"]),
    },
}

ANSWERS = {ex: {"right": list(RIGHT[ex].values()), "wrong": [regions for regions, _ in WRONG[ex].values()]}
           for ex in RIGHT}
NAMES = {(ex, "right", j): name for ex in RIGHT for j, name in enumerate(RIGHT[ex])}
NAMES |= {(ex, "wrong", j): name for ex in WRONG for j, name in enumerate(WRONG[ex])}
_GRADED: dict = {}


@pytest.fixture(scope="module")
def graded():
    """The variants graded once per session, Sections 2-6 only."""
    if not _GRADED:
        with pytest.MonkeyPatch.context() as mp:
            mp.setenv("HYDROLAB_HEADLESS", "1")
            _GRADED.update(grade(STEM, ANSWERS, sections=SECTIONS))
    return _GRADED


def _failed(shown: str) -> list[str]:
    return [line.strip() for line in shown.splitlines() if line.strip().startswith("failed")]


@pytest.mark.parametrize("stem, exercise, kind, j", cases(STEM, ANSWERS),
                         ids=lambda v: NAMES.get(v, v) if isinstance(v, tuple) else str(v))
def test_a_right_answer_gets_full_marks_and_a_wrong_one_loses_points_saying_why(graded, stem, exercise, kind, j):
    assert_fair(graded[exercise, kind, j], kind)


@pytest.mark.parametrize("exercise, name", [(ex, n) for ex in WRONG for n in WRONG[ex]])
def test_a_wrong_answer_loses_the_parts_its_mistake_touches_and_only_those(graded, exercise, name):
    j = list(WRONG[exercise]).index(name)
    _, _, shown = graded[exercise, "wrong", j]
    lost = [line[len("failed  "):] for line in _failed(shown)]
    expected = WRONG[exercise][name][1]
    assert len(lost) == len(expected) and all(
        any(line.startswith(part) for line in lost) for part in expected), shown


def test_the_sections_graded_hold_every_exercise_and_skip_the_front_run():
    kept = variants.cells(STEM, SECTIONS)
    ids = {variants.grade_id(c) for c in kept}
    assert {f"{ex}-{k}" for ex in ANSWERS for k in ("solution", "test")} <= ids
    assert not any("run(Scene(" in c.source for c in kept)


def test_every_exercise_of_the_notebook_has_a_right_and_two_wrong_variants():
    notebook = {variants.grade_id(c).rsplit("-", 1)[0] for c in variants.cells(STEM)
                if c.metadata.get("nbgrader", {}).get("grade")}
    assert notebook == set(ANSWERS)
    assert all(len(v["right"]) >= 1 and len(v["wrong"]) >= 2 for v in ANSWERS.values())

