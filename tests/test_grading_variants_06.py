"""Fair grading of notebook 06's exercises (6.1 three increments, 6.2 the clock of a doubled D,
6.3 the strains from two moduli, 6.4 the closed plate on c alone), part by part, with the shared
grader of ``variants.py``: the notebook's cells run once in this process, and at each answer cell
every variant replaces the solution region and is graded by the instructor's test cell (hidden
checks included).

Right answers written differently get full marks: predictions given as sympy or Fraction numbers,
runs built with edit functions of their own, the strains from E and ν in sympy, and the reduced
step solved through the generalised eigenvectors of (K_c, S_h) instead of one solve per step.
Plausible wrong answers lose the parts of their mistake, each failed part saying what was checked:
two increments instead of three, the prediction of a clock that slows down, the staircase left at
200 s on the halved clock, the two moduli exchanged, c in kmol/m³, the in-plane strain for the
volume strain, the sign of χ, and the coupling's storage left out of the step (X for S_h: plain
diffusion).  The wrong ones are the notebook's own solution with one mistake each, so they follow
the solution as it changes.  Two wrong answers for 6.1, 6.2 and 6.4 (each variant reruns a scene,
or 120 dense solves), so that grading stays under 10 s of CPU.
"""
import re

import nbformat
import pytest

from variants import NOTEBOOKS, assert_fair, cases, grade, grade_id, one_mistake, solution

STEM = "06_example1_free_swelling"

pytestmark = pytest.mark.xdist_group(f"notebook-{STEM}")

S61, = solution(STEM, "ex-06-1")
S62, = solution(STEM, "ex-06-2")
S63, = solution(STEM, "ex-06-3")
S64, = solution(STEM, "ex-06-4")

RIGHT_61 = (
    "import sympy\n"
    "ex6_1_predicted_ratio = sympy.Rational(60, 100)        # final levels, 60 against 100 mol/m³\n"
    "def three_steps(d):\n"
    "    for b in d['dirichlet']:\n"
    "        if b['field'] == 'c':\n"
    "            b['value']['count'] = 3\n"
    "    d['time']['hold_steps'] = 3\n"
    "ex6_1_run = variant(three_steps, 'three increments, by hand')\n"
    "k_ = int(np.argmin(np.abs(ex6_1_run.times - T_FIG)))\n"
    "ux, uy = ex6_1_run.probe('corner', 'u')[k_]\n"
    "ex6_1_measured_ratio = np.hypot(ux, uy) / np.hypot(*u_corner)\n")
RIGHT_62 = (
    "from fractions import Fraction\n"
    "ex6_2_predicted_factor = Fraction(1, 2)\n"
    "def faster(d):\n"
    "    d['material']['D'] = mat.D * 2\n"
    "    for key in ('t_end', 'first_step'):\n"
    "        d['time'][key] *= 0.5\n"
    "    for b in d['dirichlet']:\n"
    "        if b['field'] == 'c':\n"
    "            b['value']['interval'] = b['value']['interval'] / 2\n"
    "ex6_2_run = variant(faster, 'twice the diffusivity')\n")
RIGHT_63 = (
    "import sympy as sp\n"
    "E_, nu_ = sp.Float(mat.E), sp.Float(mat.nu)\n"
    "lam_, mu_ = E_ * nu_ / ((1 + nu_) * (1 - 2 * nu_)), E_ / (2 * (1 + nu_))\n"
    "ex6_3_free = mat.RT * 100 / (lam_ + mu_)                 # a sympy Float\n"
    "ex6_3_uniaxial = mat.RT * 100 / (lam_ + 2 * mu_)\n")
RIGHT_64 = (
    "import scipy.linalg as sla\n"
    "S = X_h - chi * mat.RTc0 * G_h                         # SPD for both conventions here\n"
    "w, V = sla.eigh(Kc_h, S)                               # Kc v = w S v, Vᵀ S V = I\n"
    "a = V.T @ S @ np.asarray(c_init, dtype=float)          # modal amplitudes\n"
    "out = [a]\n"
    "for dt in np.diff(np.asarray(times, dtype=float)):\n"
    "    out.append(out[-1] / (1 + dt * w))\n"
    "return [V @ a_ for a_ in out]                          # a list of rows\n")

ANSWERS = {
    "ex-06-1": {
        "right": [RIGHT_61],
        "wrong": [one_mistake(S61, ("ex6_1_predicted_ratio = 3 / 5", "ex6_1_predicted_ratio = 5 / 3")),
                  one_mistake(S61, ("set_staircase(d, count=3)", "set_staircase(d, count=2)"))],
    },
    "ex-06-2": {
        "right": [RIGHT_62],
        "wrong": [one_mistake(S62, ("ex6_2_predicted_factor = 0.5", "ex6_2_predicted_factor = 2.0")),
                  one_mistake(S62, ("set_staircase(d, interval=100.0)", ""))],
    },
    "ex-06-3": {
        "right": [RIGHT_63],
        "wrong": [one_mistake(S63, ("ex6_3_free = mat.RT * 100.0 / (mat.lam + mat.mu)",
                                    "ex6_3_free = mat.RT * 100.0 / (mat.lam + 2 * mat.mu)"),
                              ("ex6_3_uniaxial = mat.RT * 100.0 / (mat.lam + 2 * mat.mu)",
                               "ex6_3_uniaxial = mat.RT * 100.0 / (mat.lam + mat.mu)")),
                  one_mistake(S63, ("mat.RT * 100.0 / (mat.lam + 2", "mat.RT * 0.1 / (mat.lam + 2")),
                  one_mistake(S63, ("mat.RT * 100.0 / (mat.lam + mat.mu)", "mat.RT * 100.0 / (2 * (mat.lam + mat.mu))"))],
    },
    "ex-06-4": {
        "right": [RIGHT_64],
        "wrong": [one_mistake(S64, ("S = X_h - chi", "S = X_h + chi")),
                  one_mistake(S64, ("np.linalg.solve(S + dt * Kc_h, S @ cs[-1])",
                                    "np.linalg.solve(X_h + dt * Kc_h, X_h @ cs[-1])"))],
    },
}
#: the parts each wrong answer must lose, as the start of the part's title (it keeps the others)
LOSES = {
    ("ex-06-1", 0): ["the predicted ratio"],
    ("ex-06-1", 1): ["the run", "the measured ratio"],
    ("ex-06-2", 0): ["the predicted factor"],
    ("ex-06-2", 1): ["the variant's states"],
    ("ex-06-3", 0): ["the free", "the strain"],
    ("ex-06-3", 1): ["the strain"],
    ("ex-06-3", 2): ["the free"],
    ("ex-06-4", 0): ["swelling", "printed"],
    ("ex-06-4", 1): ["swelling", "printed"],
}

_GRADED: dict = {}


@pytest.fixture(scope="module")
def graded():
    """The variants graded once per session, headless, on one BLAS
    thread (dense solves of a few hundred unknowns: more threads only contend on shared cores)."""
    if not _GRADED:
        from threadpoolctl import threadpool_limits
        mp = pytest.MonkeyPatch()
        mp.setenv("HYDROLAB_HEADLESS", "1")
        try:
            with threadpool_limits(1):
                _GRADED.update(grade(STEM, ANSWERS))
        finally:
            mp.undo()
    return _GRADED


@pytest.mark.parametrize("stem, exercise, kind, j", cases(STEM, ANSWERS),
                         ids=lambda s: re.sub(r"[^A-Za-z0-9]+", "-", str(s)))
def test_a_right_answer_gets_full_marks_and_a_wrong_one_loses_points_saying_why(graded, stem, exercise, kind, j):
    assert_fair(graded[exercise, kind, j], kind)
    assert "answer cell:" not in graded[exercise, kind, j][2], graded[exercise, kind, j][2]


def _failed(shown: str) -> list[str]:
    return [re.sub(r"^\s*failed\s+", "", line) for line in shown.splitlines() if line.strip().startswith("failed")]


@pytest.mark.parametrize("exercise, j", sorted(LOSES), ids=lambda s: re.sub(r"[^A-Za-z0-9]+", "-", str(s)))
def test_a_wrong_answer_loses_the_parts_of_its_mistake_and_keeps_the_others(graded, exercise, j):
    score, points, shown = graded[exercise, "wrong", j]
    failed, lost = _failed(shown), LOSES[exercise, j]
    assert all(any(f.startswith(x) for x in lost) for f in failed), shown
    assert all(any(f.startswith(x) for f in failed) for x in lost), shown


def test_every_exercise_is_covered_with_one_right_and_two_wrong_answers():
    nb = nbformat.read(NOTEBOOKS / f"{STEM}.ipynb", as_version=4)
    tests = {grade_id(c).rsplit("-", 1)[0] for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade")}
    assert tests == set(ANSWERS)
    assert all(len(v["right"]) >= 1 and len(v["wrong"]) >= 2 for v in ANSWERS.values())
    assert {e for e, _ in LOSES} == set(ANSWERS)
    assert all((e, j) in LOSES for e, v in ANSWERS.items() for j in range(len(v["wrong"])))


def test_each_test_cell_scores_by_parts_that_sum_to_its_points():
    nb = nbformat.read(NOTEBOOKS / f"{STEM}.ipynb", as_version=4)
    for c in nb.cells:
        meta = c.metadata.get("nbgrader", {})
        if not meta.get("grade"):
            continue
        assert "Checks(" in c.source and c.source.rstrip().endswith("checks.score()"), meta["grade_id"]
        parts = [float(p) for p in re.findall(r"checks\.part\(.+?,\s*([0-9.]+)\):", c.source)]
        loops = 2 if "for ex6_4_conv in" in c.source else 1       # 6.4: one part per convention
        assert sum(parts) * loops == meta["points"], meta["grade_id"]
