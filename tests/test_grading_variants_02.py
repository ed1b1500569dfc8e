"""Fair grading of notebook 02's exercises, answer by answer, with the course's grader of answer
variants (``tests/variants.py``): the notebook's cells run in this process, headless, in order, up
to the last exercise graded; at each answer cell every variant replaces the solution regions in a
copy of the namespace and is graded by the instructor's test cell, hidden checks included.  Each
right answer, written differently from the solution, gets full marks; each plausible wrong one
loses the points of the parts it gets wrong, and each failed part says what was checked.  The
wrong ones are the notebook's own solution with one mistake each, so they follow the solution as
it changes.

2.1 (the steady swelling at 50 mol/m³): right are the 20 mol/m³ run scaled by the linear model
(an int step) and the closed form in sympy (a sympy step and prediction); wrong are the sign of
χ, the strain for the displacement (no L), ``c_b`` overwritten, and the measurement at the old
step.  2.2 (the ions taken up): right are sympy's storage of §7 with Simpson's rule on c + c0 ε,
and the closed form with a mean over the grid; wrong are the content without c0 ε, the plate's
modulus for the column's, the conventions swapped, and c0 ε with the wrong sign.  2.3 (the
laterally free bar): right are the answer written from the free body's modulus K and the inverse of
the stiffness matrix (a sympy D_eff); wrong are the column's uniaxial strain, the sign of the
c0 term, D·S for D/S and the sign of k.  2.4 (the layer's time scale): right are D/S from
``effective_diffusivity`` with a fitted slope and a sympy ratio, and the rate a_0² D/S with the
difference of the two logs; wrong are D for D/S, the mode of a layer held at both faces, the log of
the two gaps inverted, the log of c instead of c_b − c, and the ratio inverted.  nbgrader's stub
scores nothing.
"""
import re

import nbformat
import pytest

from variants import NOTEBOOKS, assert_fair, grade, one_mistake, solution

STEM = "02_governing"

pytestmark = pytest.mark.xdist_group(f"notebook-{STEM}")

S21, = solution(STEM, "ex-02-1")
S22, = solution(STEM, "ex-02-2")
S23, = solution(STEM, "ex-02-3")
S24_PRED, S24_MEAS, S24_RATIO = solution(STEM, "ex-02-4")

_LOG = "np.log((1.0 - c_[0, 0]) / (1.0 - c_[0, 1]))"
_TABLE1 = "R: swell.R, T: swell.T, c0: swell.c0, M_s: swell.oedometric"

#: {exercise: {kind: [variant, ...]}}, a variant being the list of its solution regions, and the
#: score each wrong one must get (the points of the parts it does not get wrong)
ANSWERS = {
    "ex-02-1": {
        "right": [
            ["ex2_1_c_b = 50                                         # an int\n"
             "ex2_1_u_predicted = ex2_1_c_b / c_b * u_end['swelling'][-1]   # linear in the step\n"
             "ex2_1_u_measured = analytic.concentration_load(np.array([0.0, L]), np.array([1e3, 1e9]), swell, L,\n"
             "                                               ex2_1_c_b)[1][-1, -1]\n"],
            ["ex2_1_c_b = sp.Integer(50)\n"
             "cb_, L_, M_ = sp.symbols('c_b L M', positive=True)\n"
             "u_closed = -chi * R * T * cb_ * L_ / M_                 # sympy, evaluated at Table 1\n"
             "ex2_1_u_predicted = u_closed.subs({chi: swell.chi, R: swell.R, T: swell.T, cb_: ex2_1_c_b,\n"
             "                                   L_: L, M_: swell.oedometric})\n"
             "ex2_1_u_measured = float(analytic.concentration_load([L], [1e9], swell, L, 50.0)[1][0, 0])\n"]],
        "wrong": [
            [one_mistake(S21, ("-swell.chi * swell.RT", "swell.chi * swell.RT"))],          # the sign of χ
            [one_mistake(S21, ("* L / swell.oedometric", "/ swell.oedometric"))],           # ε for u(L)
            [one_mistake(S21, ("ex2_1_c_b = 50.0", "ex2_1_c_b = c_b = 50.0"))],             # c_b overwritten
            [one_mistake(S21, ("L, ex2_1_c_b)[1]", "L, c_b)[1]"))]]},                       # the old step
    "ex-02-2": {
        "right": [
            ["from scipy.integrate import simpson\n"
             "ex2_2_predicted = {name: S_column.subs({chi: chi_, " + _TABLE1 + "})\n"
             "                   for name, chi_ in (('swelling', -1), ('printed', 1))}   # sympy numbers\n"
             "ex2_2_measured = {}\n"
             "for m_ in materials:\n"
             "    xs_ = np.linspace(0.0, L, 11)\n"
             "    c_, u_ = analytic.concentration_load(xs_, [1e9], m_, L, c_b)\n"
             "    eps_ = np.gradient(u_[:, 0], xs_)                  # u is linear at the steady state\n"
             "    ex2_2_measured[m_.convention] = simpson(c_[:, 0] + m_.c0 * eps_, x=xs_) / (c_b * L)\n"],
            ["ex2_2_predicted = {m_.convention: 1 - m_.chi * m_.RT * m_.c0 / m_.oedometric\n"
             "                   for m_ in (swell, printed)}\n"
             "ex2_2_measured = {}\n"
             "for m_ in (printed, swell):\n"
             "    xs_ = np.linspace(0.0, L, 7)\n"
             "    c_, u_ = analytic.concentration_load(xs_, [1e9], m_, L, c_b)\n"
             "    ex2_2_measured[m_.convention] = (np.mean(c_) * L + m_.c0 * u_[-1, 0]) / (c_b * L)\n"]],
        "wrong": [
            [one_mistake(S22, (" + ex2_2_m.c0 * (ex2_2_u[-1, 0] - ex2_2_u[0, 0])", ""))],  # no c0 ε
            [one_mistake(S22, ("m_.storage(m_.oedometric)", "m_.storage(m_.lam + m_.mu)"))],  # the plate's
            [one_mistake(S22, ("{m_.convention: m_.storage",                               # swapped
                               "{('printed' if m_.convention == 'swelling' else 'swelling'): m_.storage"))],
            [one_mistake(S22, (" + ex2_2_m.c0 *", " - ex2_2_m.c0 *"))]]},                  # −c0 ε
    "ex-02-3": {
        "right": [
            ["K_ = lam + 2 * mu_l / 3                              # the free body's modulus\n"
             "ex2_3_S_bar = 1 - chi * R * T * c0 / K_\n"
             "ex2_3_sigma_coeff = c0 / (3 * K_)\n"
             "ex2_3_D_eff = swell.effective_diffusivity(swell.bulk)\n"],
            ["Cm = lam * sp.ones(3, 3) + 2 * mu_l * sp.eye(3)       # normal stresses = Cm ε + χ RT c\n"
             "strains = Cm.inv() * (sp.Matrix([ex2_3_sigma, 0, 0]) - chi * R * T * c_u * sp.ones(3, 1))\n"
             "ev_ = sp.factor(sum(strains))\n"
             "ex2_3_S_bar = sp.factor(1 + c0 * sp.diff(ev_, c_u))\n"
             "ex2_3_sigma_coeff = sp.factor(c0 * sp.diff(ev_, ex2_3_sigma))\n"
             "ex2_3_D_eff = sp.Float(swell.D) / ex2_3_S_bar.subs({lam: swell.lam, mu_l: swell.mu, chi: -1,\n"
             "                                                   R: swell.R, T: swell.T, c0: swell.c0})\n"]],
        "wrong": [
            [one_mistake(S23, ("ex2_3_ev = exx + eyy + ezz", "ex2_3_ev = exx"))],          # uniaxial strain
            [one_mistake(S23, ("sp.factor(1 + c0 *", "sp.factor(1 - c0 *"))],              # sign of c0 ε̇
            [one_mistake(S23, ("ex2_3_D_eff = swell.D / float(", "ex2_3_D_eff = swell.D * float("))],  # D S
            [one_mistake(S23, ("sp.factor(c0 * ex2_3_ev_sol.diff(ex2_3_sigma))",           # sign of k
                               "sp.factor(-c0 * ex2_3_ev_sol.diff(ex2_3_sigma))"))]]},
    "ex-02-4": {
        "right": [
            ["return (2 * length / np.pi) ** 2 / m.effective_diffusivity()\n",
             "c_, _ = analytic.concentration_load(np.zeros(1), np.array([t1, t2]), m, length, c_b)\n"
             "slope = np.polyfit([t1, t2], np.log(c_b - c_[0]), 1)[0]      # log(c_b − c) = const − t/τ1\n"
             "return -1 / slope\n",
             "ex2_4_ratio_predicted = (S_column.subs({chi: -1, " + _TABLE1 + "})\n"
             "                         / S_column.subs({chi: 1, " + _TABLE1 + "}))   # sympy\n"],
            ["a0 = np.pi / (2 * length)\n"
             "return m.storage(m.oedometric) / (a0**2 * m.D)\n",
             "c_, _ = analytic.concentration_load(np.array([0.0]), [t1, t2], m, length, c_b)\n"
             "gap1, gap2 = np.subtract(c_b, c_).ravel()                # c_b − c(0, t) at the two times\n"
             "return (t2 - t1) / (np.log(gap1) - np.log(gap2))\n",
             "ex2_4_ratio_predicted = ex2_4_tau_predicted(swell, L) / ex2_4_tau_predicted(printed, L)\n"]],
        "wrong": [
            [one_mistake(S24_PRED, ("4 * m.storage(m.oedometric) * length**2", "4 * length**2")),  # D for D/S
             S24_MEAS, S24_RATIO],
            [one_mistake(S24_PRED, ("4 * m.storage", "m.storage")), S24_MEAS, S24_RATIO],  # a_0 = π/L
            [S24_PRED, one_mistake(S24_MEAS, (_LOG, "np.log((1.0 - c_[0, 1]) / (1.0 - c_[0, 0]))")),
             S24_RATIO],                                                                    # log inverted
            [S24_PRED, one_mistake(S24_MEAS, (_LOG, "np.log(c_[0, 0] / c_[0, 1])")), S24_RATIO],  # c, not c_b − c
            [S24_PRED, S24_MEAS, one_mistake(
                S24_RATIO, ("swell.storage(swell.oedometric) / printed.storage(printed.oedometric)",
                            "printed.storage(printed.oedometric) / swell.storage(swell.oedometric)"))]]},
}
#: the score each wrong variant gets: the points of the parts its mistake leaves right
WRONG_SCORES = {"ex-02-1": [0.5, 0.5, 0.75, 0.75], "ex-02-2": [1.0, 1.0, 1.0, 1.0],
                "ex-02-3": [0.0, 0.75, 2.25, 2.25], "ex-02-4": [2.0, 2.0, 2.0, 2.0, 2.0]}
_STUB = "# YOUR CODE HERE\nraise NotImplementedError()\n"          # nbgrader's student version
STUBS = {key: [[_STUB] * len(solution(STEM, key))] for key in ANSWERS}

_GRADED: dict = {}


@pytest.fixture(scope="module")
def graded():
    """The answers of notebook 02 graded once per test session, headless."""
    import matplotlib
    import matplotlib.pyplot as plt
    matplotlib.use("Agg")
    if not _GRADED:
        with pytest.MonkeyPatch.context() as mp:
            mp.setenv("HYDROLAB_HEADLESS", "1")
            answers = {key: {**kinds, "stub": STUBS[key]} for key, kinds in ANSWERS.items()}
            _GRADED.update(grade(STEM, answers))
            plt.close("all")
    return _GRADED


CASES = [pytest.param(key, kind, j, id=f"{key}-{kind}{j}")
         for key, kinds in ANSWERS.items() for kind, variants_ in kinds.items() for j in range(len(variants_))]


@pytest.mark.parametrize("key, kind, j", CASES)
def test_a_right_answer_gets_full_marks_and_a_wrong_one_loses_points_saying_why(graded, key, kind, j):
    assert_fair(graded[key, kind, j], kind)
    score, points, shown = graded[key, kind, j]
    assert "answer cell:" not in shown, shown          # the variant's own cell runs through
    if kind == "wrong":
        assert score == WRONG_SCORES[key][j], shown     # loses its own parts' points, keeps the others'


@pytest.mark.parametrize("key", list(ANSWERS))
def test_the_unanswered_stub_scores_nothing_each_part_saying_why(graded, key):
    score, points, shown = graded[key, "stub", 0]
    assert score == 0 and points > 0, shown
    failed = [line for line in shown.splitlines() if line.strip().startswith("failed")]
    assert failed and all(re.search(r"\): .+", line) for line in failed), shown


def test_every_exercise_of_02_has_a_right_variant_and_two_wrong_ones():
    nb = nbformat.read(NOTEBOOKS / f"{STEM}.ipynb", as_version=4)
    tests = [c for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade")]
    assert {c.metadata["nbgrader"]["grade_id"].rsplit("-", 1)[0] for c in tests} == set(ANSWERS)
    assert all("Checks(" in c.source and c.source.rstrip().endswith("checks.score()") for c in tests)
    assert all(len(v["right"]) >= 1 and len(v["wrong"]) >= 2 for v in ANSWERS.values())
    assert {k: len(v["wrong"]) for k, v in ANSWERS.items()} == {k: len(v) for k, v in WRONG_SCORES.items()}

