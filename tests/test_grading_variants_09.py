"""Fair grading of notebook 09's exercises (Example 4: the balance from conservation, the slowest
mode's decay time predicted and computed, ten times the diffusivity), answer by answer, with the
shared grader ``tests/variants.py``: the notebook's set-up, Section 2 (Exercise 9.1) and Section 7
(Exercises 9.2-9.4) run in this process; at each answer cell every variant replaces the solution
regions in a copy of the namespace and is graded by the instructor's test cell, hidden checks
included.  Sections 3-6 (the refined runs, the most expensive cells of the notebook) are read by
no exercise and left out.

Right answers written differently get full marks: exact sympy Rationals for 9.1; sympy with E and ν, and hydrolab's own ``storage_limits`` of Table 1,
for 9.2; dense NumPy elimination and the eigenvalues of A⁻¹K_c for 9.3; a sympy factor and dict
updates for 9.4.  Plausible wrong answers lose points, each failed part saying what was checked;
they are the notebook's solution with one mistake each, so they follow it as it changes.  Each
wrong answer's expected score is written beside it: a mistake costs the parts it gets wrong.
"""
import nbformat
import pytest

from variants import NOTEBOOKS, assert_fair, cases, grade, one_mistake, solution

STEM = "09_example4_symmetric_load"
SECTIONS = {2, 7}

pytestmark = pytest.mark.xdist_group(f"notebook-{STEM}")

S1 = solution(STEM, "ex-09-1")[0]
S2 = solution(STEM, "ex-09-2")[0]
S3 = solution(STEM, "ex-09-3")[0]
S4 = solution(STEM, "ex-09-4")[0]

RIGHT = {
    "ex-09-1": [
        "import sympy as sp\n"
        "c0, dc = sp.Rational(159, 1000), sp.Rational(441, 1000)     # kmol/m³\n"
        "column = sp.Rational(1, 80)                                 # one column of the 80, over L_x\n"
        "ex9_1_balance_two_cells = c0 + dc * 2 * (2 * column)\n"
        "ex9_1_balance_left_only = c0 + dc * column\n"],
    "ex-09-2": [
        "import sympy as sp\n"
        "E, nu, D, L = sp.Float(1.08e6), sp.Rational(1, 10), sp.Float(4.9e-10), sp.Rational(11, 1000)\n"
        "RTc0 = sp.Float(8.314) * 298 * 159\n"
        "lam, mu = E * nu / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))\n"
        "tau = lambda modulus: L**2 * (1 + RTc0 / modulus) / (sp.pi**2 * D)\n"
        "ex9_2_tau_confined, ex9_2_tau_free = tau(lam + 2 * mu), tau(lam + mu)\n",
        "from hydrolab.course.example4 import TABLE1, storage_limits\n"
        "ex9_2_tau_confined, ex9_2_tau_free = ((LX / 2) ** 2 * s / (np.pi**2 * TABLE1.D)\n"
        "                                      for s in storage_limits(TABLE1))\n"],
    "ex-09-3": [
        "s = assemble_system(problem)\n"
        "fixed = set(s.fixed().tolist())\n"
        "u_free = [k for k in range(s.n_u) if k not in fixed]\n"
        "c_free = [k for k in range(s.n_c) if s.n_u + k not in fixed]\n"
        "K = s.K_s.toarray()[np.ix_(u_free, u_free)]\n"
        "M = s.M.toarray()[np.ix_(u_free, c_free)]\n"
        "A = s.X.toarray()[np.ix_(c_free, c_free)] + problem.material.RTc0 * M.T @ np.linalg.solve(K, M)\n"
        "rates = np.sort(np.linalg.eigvals(np.linalg.solve(A, s.K_c.toarray()[np.ix_(c_free, c_free)])).real)\n"
        "return 1.0 / rates[1]                        # rates[0] ~ 0: the balance\n"],
    "ex-09-4": [
        "import sympy as sp\n"
        "ex9_4_time_factor = sp.Rational(1, 10)\n"
        "ex9_4_data['material'].update(D=mat.D * 10)\n"
        "ex9_4_data['time'].update({k: ex9_4_data['time'][k] / 10 for k in ('t_end', 'first_step')})\n"],
}

#: {exercise: [(the mistake, its regions, the score it must get)]}
WRONG = {
    "ex-09-1": [
        ("two columns in all, not at each end", one_mistake(S1, ("DC * 4 * H", "DC * 2 * H")), 0.5),
        ("the left end's increment spread over the half plate only",
         one_mistake(S1, ("DC * H / LX", "DC * H / (LX / 2)")), 0.5),
        ("in mol/m³, not kmol/m³", one_mistake(S1, ("(C0 + DC * 4 * H / LX) / KMOL", "C0 + DC * 4 * H / LX"),
                                                ("(C0 + DC * H / LX) / KMOL", "C0 + DC * H / LX")), 0.0)],
    "ex-09-2": [
        ("the full length: the odd mode", one_mistake(S2, ("ex9_2_L = LX / 2", "ex9_2_L = LX")), 0.0),
        ("the two storages swapped", one_mistake(
            S2, ("ex9_2_tau_confined = ex9_2_L**2 * S_CONF", "ex9_2_tau_confined = ex9_2_L**2 * S_FREE"),
            ("ex9_2_tau_free = ex9_2_L**2 * S_FREE", "ex9_2_tau_free = ex9_2_L**2 * S_CONF")), 0.0),
        ("the confined storage taken as 1 (no coupling)", one_mistake(S2, ("* S_CONF", "* 1")), 1.0)],
    "ex-09-3": [
        ("A without the coupling: X alone", one_mistake(
            S3, (" + problem.material.RTc0 * (M.T @ KinvM)", "")), 2.0),
        ("the scene's material, not the problem's", one_mistake(S3, ("problem.material.RTc0", "mat.RTc0")), 2.0)],
    "ex-09-4": [
        ("times scale like D: a factor 10", one_mistake(S4, ("ex9_4_time_factor = 0.1", "ex9_4_time_factor = 10")), 1.0),
        ("D left unchanged", one_mistake(S4, ('ex9_4_data["material"]["D"] = 10 * mat.D\n', "")), 1.0),
        ("t_end scaled, the first step not", one_mistake(
            S4, ('ex9_4_data["time"]["first_step"] *= ex9_4_time_factor\n', "")), 1.0)],
}

ANSWERS_09 = {key: {"right": RIGHT[key], "wrong": [regions for _, regions, _ in WRONG[key]]} for key in RIGHT}

_GRADED: dict = {}


@pytest.fixture
def graded(monkeypatch):
    """The answers of notebook 09 graded once per test session, headless, on one BLAS thread
    (dense eigenproblems of a few hundred unknowns: more threads only contend on shared cores)."""
    monkeypatch.setenv("HYDROLAB_HEADLESS", "1")
    if not _GRADED:
        from threadpoolctl import threadpool_limits
        with threadpool_limits(1):
            _GRADED.update(grade(STEM, ANSWERS_09, sections=SECTIONS))
    return _GRADED


@pytest.mark.parametrize("stem, key, kind, j", [
    pytest.param(*case, id=f"{case[1]}-{case[2]}{case[3]}") for case in cases(STEM, ANSWERS_09)])
def test_a_right_answer_gets_full_marks_and_a_wrong_one_loses_points_saying_why(graded, stem, key, kind, j):
    assert_fair(graded[key, kind, j], kind)


@pytest.mark.parametrize("key, j", [pytest.param(key, j, id=f"{key}-{name}")
                                    for key, wrong in WRONG.items() for j, (name, _, _) in enumerate(wrong)])
def test_each_wrong_answer_loses_the_parts_it_gets_wrong_and_keeps_the_others(graded, key, j):
    score, points, shown = graded[key, "wrong", j]
    assert score == WRONG[key][j][2], shown


def test_every_exercise_of_09_has_a_right_variant_and_two_wrong_ones():
    nb = nbformat.read(NOTEBOOKS / f"{STEM}.ipynb", as_version=4)
    graded_cells = [c for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade")]
    assert {c.metadata["nbgrader"]["grade_id"].rsplit("-", 1)[0] for c in graded_cells} == set(ANSWERS_09)
    assert all("Checks(" in c.source and c.source.rstrip().endswith("checks.score()") for c in graded_cells)
    assert all(len(v["right"]) >= 1 and len(v["wrong"]) >= 2 for v in ANSWERS_09.values())
