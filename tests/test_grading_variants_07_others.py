"""Fair grading of notebook 07's Exercises 7.1, 7.2 and 7.4 by the notebook's own test cells, part
by part (7.3 has its own file, ``test_grading_variants_07.py``).

Right answers written differently get full marks: 7.1 in sympy numbers and from the stress rather
than the closed form, 7.2 assembled with sparse gradient and average operators and solved by
``spsolve``, 7.4 from E and ν directly with E' as a sympy number.  Plausible wrong answers lose
points, each failed part saying what was checked: the reaction's sign, the half thickness for L_y,
the stiffer gel swelling more; M transposed in equilibrium, the lumped X, χ left out; E' left at
λ* + 2μ, D' without γ, c0' without β.
"""
import re

import pytest

from variants import assert_fair, cases, cells, grade, grade_id, one_mistake, solution

STEM = "07_example2_constrained_ends"
OWN_FILE = {"ex-07-3"}                      # graded in test_grading_variants_07.py

pytestmark = pytest.mark.xdist_group(f"notebook-{STEM}")

S1, = solution(STEM, "ex-07-1")
S2, = solution(STEM, "ex-07-2")
S4, = solution(STEM, "ex-07-4")

RIGHT_1 = ("import sympy as sp\n"
           "eps_yy = sp.Float(mat.RT * C_B, 30) / (mat.lam + 2 * mat.mu)          # σ_yy = 0\n"
           "ex7_1_u_inf = eps_yy * L\n"
           "ex7_1_reaction = -(mat.lam * eps_yy - mat.RT * C_B) * LY               # −σ_xx L_y\n"
           "stiff = Material(E=2 * mat.E, nu=mat.nu)\n"
           "ex7_1_u_inf_2E = np.float64(stiff.RT * C_B * L / stiff.oedometric)\n")

RIGHT_2 = ("import scipy.sparse as sps\n"
           "from scipy.sparse.linalg import spsolve\n"
           "n, h = n_el + 1, length / n_el\n"
           "ones = np.ones(n_el)\n"
           "G = sps.diags([-ones, ones], [0, 1], shape=(n_el, n))           # h × the gradient on each element\n"
           "A = sps.diags([ones / 2, ones / 2], [0, 1], shape=(n_el, n))    # the element average\n"
           "K1 = (G.T @ G) / h\n"
           "X = h * (A.T @ A) + h / 12 * (G.T @ G)                          # the consistent mass\n"
           "M = G.T @ A                                                     # ∫ N_a' N_b\n"
           "Z = sps.csr_matrix((n, n))\n"
           "keep = np.r_[1:n, n:2 * n - 1]\n"
           "u_hist, c_hist = [np.zeros(n)], [np.zeros(n)]\n"
           "for k in range(1, len(times)):\n"
           "    dt = times[k] - times[k - 1]\n"
           "    A_full = sps.bmat([[material.oedometric * K1, material.chi * material.RT * M],\n"
           "                       [material.c0 * M.T, X + dt * material.D * K1]]).tocsr()\n"
           "    y_old = np.r_[u_hist[-1], c_hist[-1]]\n"
           "    b = np.r_[np.zeros(n), material.c0 * (M.T @ u_hist[-1]) + X @ c_hist[-1]]\n"
           "    y = np.zeros(2 * n)\n"
           "    y[2 * n - 1] = c_b(times[k])\n"
           "    b = b - A_full @ y\n"
           "    y[keep] = spsolve(A_full[keep][:, keep].tocsc(), b[keep])\n"
           "    u_hist.append(y[:n])\n"
           "    c_hist.append(y[n:])\n"
           "return np.array(u_hist), np.array(c_hist)\n")

RIGHT_4 = ("import sympy as sp\n"
           "E, nu = mat.E, mat.nu\n"
           "ex7_4_E = sp.Float(E / ((1 + nu) * (1 - 2 * nu)), 30)      # 2(λ + μ)\n"
           "gamma = 1 + mat.RT * mat.c0 / mat.oedometric\n"
           "ex7_4_c0 = (1 - 2 * nu) / (1 - nu) * mat.c0 / gamma           # β = 2μ/(λ + 2μ)\n"
           "ex7_4_D = mat.D / gamma\n"
           "d = copy.deepcopy(reduced.data)\n"
           "d[\"material\"] = {**d[\"material\"], \"E\": float(ex7_4_E), \"nu\": 0.0, \"c0\": ex7_4_c0, \"D\": ex7_4_D}\n"
           "ex7_4_run = run(Scene(d, \"1D equivalent of the plane-stress plate\"))\n")

ANSWERS = {
    "ex-07-1": {
        "right": [[RIGHT_1]],
        "wrong": [[one_mistake(S1, ("ex7_1_reaction = 2 *", "ex7_1_reaction = -2 *"))],        # the sign
                  [one_mistake(S1, ("C_B * LY /", "C_B * L /"))],                             # half the height
                  [one_mistake(S1, ("ex7_1_u_inf / 2", "ex7_1_u_inf * 2"))]],                 # stiffer swells more
    },
    "ex-07-2": {
        "right": [[RIGHT_2]],
        "wrong": [[one_mistake(S2, ("material.chi * material.RT * M]", "material.chi * material.RT * M.T]"))],
                  [one_mistake(S2, ("h / 6 * np.array([[2, 1], [1, 2]])", "h / 2 * np.eye(2)"))],   # lumped X
                  [one_mistake(S2, ("material.chi * material.RT * M]", "material.RT * M]"))]],       # χ left out
    },
    "ex-07-4": {
        "right": [[RIGHT_4]],
        "wrong": [[one_mistake(S4, (") / beta_        #", ")        #"))],                   # E' = λ* + 2μ
                  [one_mistake(S4, ("ex7_4_D = mat.D / gamma_", "ex7_4_D = mat.D"))],         # D' without γ
                  [one_mistake(S4, ("ex7_4_c0 = beta_ * mat.c0", "ex7_4_c0 = mat.c0"))]],     # c0' without β
    },
}
#: the parts each wrong answer loses, by the start of their titles (it keeps the others)
LOSES = {("ex-07-1", 0): ["the reaction"], ("ex-07-1", 1): ["the reaction"], ("ex-07-1", 2): ["u_inf of the gel"],
         ("ex-07-2", 0): ["c against", "u against", "two other"], ("ex-07-2", 1): ["c against", "u against", "two other"],
         ("ex-07-2", 2): ["c against", "u against", "two other"],
         ("ex-07-4", 0): ["the modulus", "c0' and D'", "the run"], ("ex-07-4", 1): ["c0' and D'", "the run"],
         ("ex-07-4", 2): ["c0' and D'", "the run"]}

_GRADED: dict = {}


@pytest.fixture
def graded(monkeypatch):
    """The variants graded once per test session."""
    monkeypatch.setenv("HYDROLAB_HEADLESS", "1")
    if not _GRADED:
        _GRADED.update(grade(STEM, ANSWERS))
    return _GRADED


@pytest.mark.parametrize("stem, exercise, kind, j", cases(STEM, ANSWERS))
def test_a_right_answer_gets_full_marks_and_a_wrong_one_loses_points_saying_why(graded, stem, exercise, kind, j):
    result = graded[exercise, kind, j]
    assert_fair(result, kind)
    assert "answer cell:" not in result[2], result[2]


@pytest.mark.parametrize("exercise, j", sorted(LOSES))
def test_a_wrong_answer_loses_the_parts_of_its_mistake_only(graded, exercise, j):
    shown = graded[exercise, "wrong", j][2]
    failed = [re.sub(r"^\s*failed\s+", "", line) for line in shown.splitlines() if line.strip().startswith("failed")]
    assert all(any(f.startswith(p) for p in LOSES[exercise, j]) for f in failed), shown
    assert all(any(f.startswith(p) for f in failed) for p in LOSES[exercise, j]), shown


def test_every_exercise_is_covered_with_a_right_and_two_wrong_answers():
    exercises = {grade_id(c).rsplit("-", 1)[0] for c in cells(STEM) if grade_id(c).endswith("-solution")}
    assert exercises - OWN_FILE == set(ANSWERS)
    assert all(len(v["right"]) >= 1 and len(v["wrong"]) >= 2 for v in ANSWERS.values())
