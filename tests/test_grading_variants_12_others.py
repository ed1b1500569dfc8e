"""Fair grading of notebook 12's exercises 12.2 and 12.3, answer by answer, with the course's
grader of answer variants (``tests/variants.py``; 12.1 and 12.4 have their own file): each right
answer written differently from the solution gets full marks, and plausible wrong answers lose
points, each failed part saying what was checked.  The notebook's cells run in this process,
headless, in order, up to 12.3 (the states drawn for a reader without a kernel skipped: no
exercise reads them); at each answer cell every variant replaces the solution regions in a copy
of the namespace and is graded by the instructor's test cell, hidden checks included.

12.2 (how many terms): right are the count found from a vector of omitted terms, kept as sympy
integers, with the truncation summed from the omitted terms themselves; wrong are the exponent
without its 1/4, the omitted term counted as kept, and the errors measured with one term fewer.
12.3 (the surface's series): right are a loop over the modes with D/S for D_eff and a sympy
series of one's own symbol; wrong are the factor 4 for 8, Table 1's D_eff for every material,
and u_∞ with the wrong sign.
"""
import re

import nbformat
import pytest

import variants
from variants import assert_fair, cases, grade, one_mistake, solution

STEM = "12_interactive"
pytestmark = pytest.mark.xdist_group(f"notebook-{STEM}")

_TERMS, _MEASURE = solution(STEM, "ex-12-2")
(_SURFACE,) = solution(STEM, "ex-12-3")

ANSWERS = {
    "ex-12-2": {
        "right": [["n = 2 * np.arange(1, 400) + 1                       # the omitted term after K = 1, 2, ...\n"
                   "omitted = 4 / (np.pi * n) * np.exp(-n**2 * np.pi**2 * tau / 4)\n"
                   "return int(np.argmax(omitted < tol)) + 1\n",
                   "import sympy as sp\n"
                   "ex12_2_K = {tau: sp.Integer(ex12_2_terms(tau, 1e-10)) for tau in (0.05, 0.2, 1.0)}\n"
                   "ex12_2_truncation = {}\n"
                   "for tau, K in ex12_2_K.items():                      # the omitted terms K..59 at x = 0\n"
                   "    k = np.arange(int(K), 60)\n"
                   "    terms = 4 / np.pi * (-1.0)**k / (2 * k + 1) * np.exp(-(2 * k + 1)**2 * np.pi**2 * tau / 4)\n"
                   "    ex12_2_truncation[tau] = np.float64(abs(terms.sum()))\n"]],
        "wrong": [[one_mistake(_TERMS, ("np.pi**2 * tau / 4) >= tol", "np.pi**2 * tau) >= tol")), _MEASURE],
                  [one_mistake(_TERMS, ("return K", "return K + 1")), _MEASURE],
                  [_TERMS, one_mistake(_MEASURE, ("ex12_2_d_eff, terms=K)", "ex12_2_d_eff, terms=K - 1)"))]]},
    "ex-12-3": {
        "right": ["u = []\n"
                  "for time in np.ravel(t):\n"
                  "    tau = material.D / material.storage(material.oedometric) * time / length**2\n"
                  "    bracket = 1.0\n"
                  "    for k in range(terms):\n"
                  "        bracket -= 8 / ((2 * k + 1) * np.pi)**2 * np.exp(-((2 * k + 1) * np.pi / 2)**2 * tau)\n"
                  "    u.append(-material.chi * material.RT * c_b * length / (material.lam + 2 * material.mu) * bracket)\n"
                  "return np.array(u)\n",
                  "import sympy as sp\n"
                  "time, k = sp.Symbol('time', nonnegative=True), sp.Symbol('k', integer=True)\n"
                  "tau = material.effective_diffusivity() * time / length**2\n"
                  "series = sum(sp.Rational(8) / ((2 * j + 1)**2 * sp.pi**2) * sp.exp(-(2 * j + 1)**2 * sp.pi**2 * tau / 4)\n"
                  "             for j in range(terms))\n"
                  "u = sp.lambdify(time, -material.chi * material.RT * c_b * length / material.oedometric * (1 - series), 'numpy')\n"
                  "return np.array([float(u(v)) for v in np.ravel(t)])\n"],
        "wrong": [one_mistake(_SURFACE, ("(8 / (n**2", "(4 / (n**2")),
                  one_mistake(_SURFACE, ("tau = material.effective_diffusivity()", "tau = Material().effective_diffusivity()")),
                  one_mistake(_SURFACE, ("u_inf = -material.chi", "u_inf = material.chi"))]}}

_GRADED: dict = {}


@pytest.fixture
def graded(monkeypatch):
    """The answers of 12.2 and 12.3 graded once per test session, headless (the slider cells
    call their callback once and open no widget), the states drawn for a reader without a
    kernel left undrawn (no exercise reads them)."""
    from hydrolab.course import widgets
    monkeypatch.setenv("HYDROLAB_HEADLESS", "1")
    monkeypatch.setattr(widgets, "stills", lambda *args, **kwargs: [])
    if not _GRADED:
        _GRADED.update(grade(STEM, ANSWERS))
    return _GRADED


@pytest.mark.parametrize("stem, key, kind, j", [
    pytest.param(*case, id=f"{case[1]}-{case[2]}{case[3]}") for case in cases(STEM, ANSWERS)])
def test_a_right_answer_gets_full_marks_and_a_wrong_one_loses_points_saying_why(graded, stem, key, kind, j):
    assert_fair(graded[key, kind, j], kind)


def test_every_exercise_of_12_is_covered_here_or_by_the_file_of_12_1_and_12_4():
    """The exercises of the notebook are those graded here and those of
    ``test_grading_variants_12.py``; each here has a right variant and two wrong ones."""
    from test_grading_variants_12 import ANSWERS_12
    nb = nbformat.read(variants.NOTEBOOKS / f"{STEM}.ipynb", as_version=4)
    exercises = {c.metadata["nbgrader"]["grade_id"].rsplit("-", 1)[0] for c in nb.cells
                 if c.metadata.get("nbgrader", {}).get("grade")}
    assert exercises == set(ANSWERS) | set(ANSWERS_12) and not set(ANSWERS) & set(ANSWERS_12)
    assert set(ANSWERS) == {"ex-12-2", "ex-12-3"}
    assert all(len(v["right"]) >= 1 and len(v["wrong"]) >= 2 for v in ANSWERS.values())
    assert all("Checks(" in c.source for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade"))


def test_each_wrong_answer_loses_the_parts_it_gets_wrong_and_keeps_the_others(graded):
    """Part by part: a wrong exponent in ex12_2_terms costs the function and the counts but not
    the measurement; a measurement with one term fewer costs the measurement only; Table 1's
    D_eff for every material keeps Table 1's part and the late value."""
    score, _, shown = graded["ex-12-2", "wrong", 0]
    assert score == 0.5 and re.search(r"passed  the truncation errors", shown), shown
    score, _, shown = graded["ex-12-2", "wrong", 2]
    assert score == 1.5 and re.search(r"failed  the truncation errors", shown), shown
    score, _, shown = graded["ex-12-3", "wrong", 1]
    assert score == 1.5 and re.search(r"passed  u\(L, t\) for Table 1", shown), shown
