"""Fair grading of notebook 08's exercises (8.1 the settlements of a confined column, 8.2 the slowest
relaxation time bracketed, 8.3 the backward-Euler step of the reduced equation, 8.4 a time-refinement
study), answer by answer, with the shared grader ``variants.py``: the notebook's code cells run in
this process in order, and at each answer cell every variant is graded by the instructor's test cell
(hidden checks included), part by part.

Right answers written differently get full marks: sympy numbers and the storage factor for 8.1,
sparse shift-invert and a Cholesky-reduced eigenproblem for 8.2, an LU factor and the increment form
for 8.3, an actual march of the steps and a symmetric standard eigenproblem for 8.4.  Plausible wrong
answers (most of them the notebook's own solution with one mistake, so that they follow it) lose
points, each failed part saying what was checked.
"""
import re

import pytest

try:
    from threadpoolctl import threadpool_limits
except ImportError:                                     # no threadpoolctl: BLAS as it is
    def threadpool_limits(n):
        import contextlib
        return contextlib.nullcontext()

from variants import assert_fair, cases, cells, grade, grade_id, one_mistake, solution

STEM = "08_example3_traction"

pytestmark = pytest.mark.xdist_group(f"notebook-{STEM}")


def _sol(exercise: str) -> str:
    return solution(STEM, exercise)[0]


def _mistake(exercise: str, *edits) -> list[str]:
    return [one_mistake(_sol(exercise), *edits)]


ANSWERS = {
    "ex-08-1": {
        "right": [
            ["import sympy as sp\n"
             "sigma, h, M, r = sp.symbols('sigma h M r', real=True)\n"
             "u_dr = sigma * h / M                                   # the drained oedometer settlement\n"
             "vals = {sigma: sp.Float(ex8_1_traction), h: sp.Float(ex8_1_height),\n"
             "        M: sp.Float(mat.lam + 2 * mat.mu), r: sp.Float(mat.R * mat.T * mat.c0)}\n"
             "S = 1 + r / M                                           # the storage factor of the column\n"
             "ex8_1_u_drained = u_dr.subs(vals)\n"
             "ex8_1_u_undrained = (u_dr / S).subs(vals)\n"
             "ex8_1_ratio = sp.simplify(1 / S).subs(vals)\n"],
            ["ex8_1_u_drained = ex8_1_traction / mat.oedometric * ex8_1_height\n"
             "ex8_1_ratio = 1 / mat.storage(mat.oedometric)\n"
             "ex8_1_u_undrained = ex8_1_ratio * ex8_1_u_drained\n"],
        ],
        "wrong": [
            # the printed convention: the undrained gel softer
            _mistake("ex-08-1", ("(mat.oedometric + mat.RTc0)", "(mat.oedometric - mat.RTc0)")),
            # the ratio upside down
            _mistake("ex-08-1", ("ex8_1_u_undrained / ex8_1_u_drained", "ex8_1_u_drained / ex8_1_u_undrained")),
            # Young's modulus for the constrained one
            _mistake("ex-08-1", ("ex8_1_height / mat.oedometric", "ex8_1_height / mat.E")),
            # the sign of the traction lost
            _mistake("ex-08-1", ("ex8_1_u_undrained = ex8_1_traction", "ex8_1_u_undrained = -ex8_1_traction")),
        ],
    },
    "ex-08-2": {
        "right": [
            ["import sympy as sp\n"
             "Lx, Ly, D_ = sp.symbols('L_x L_y D', positive=True)\n"
             "tau = 1 / (D_ * ((sp.pi / (2 * Ly)) ** 2 + (sp.pi / Lx) ** 2))\n"
             "ex8_2_tau_cont = tau.subs({Lx: sp.Rational(22, 1000), Ly: sp.Rational(4, 1000),\n"
             "                           D_: sp.Rational(49, 10**11)})\n"
             "X_ = system.X[free_c][:, free_c].tocsc()\n"
             "K_ = system.K_c[free_c][:, free_c].tocsc()\n"
             "ex8_2_tau_pure = 1 / spla.eigsh(K_, k=1, M=X_, sigma=0, return_eigenvectors=False)[0]\n"
             "ex8_2_storage = sp.Float(tau1) / sp.Float(ex8_2_tau_pure)\n"],
            ["L_ = np.linalg.cholesky(system.X[free_c][:, free_c].toarray())\n"
             "Li = np.linalg.inv(L_)\n"
             "lam_min = np.linalg.eigvalsh(Li @ Kc @ Li.T)[0]         # L⁻¹ K_c L⁻ᵀ: the same eigenvalues\n"
             "ex8_2_tau_pure = 1 / lam_min\n"
             "ex8_2_tau_cont = (2 * g['ly'] * g['lx'] / np.pi) ** 2 / (mat.D * (g['lx'] ** 2 + 4 * g['ly'] ** 2))\n"
             "ex8_2_storage = tau1 * lam_min\n"],
        ],
        "wrong": [
            # a sine over the whole height: the closed bottom taken as drained
            _mistake("ex-08-2", ("(np.pi / (2 * g[\"ly\"]))", "(np.pi / g[\"ly\"])")),
            # the storage upside down
            _mistake("ex-08-2", ("tau1 / ex8_2_tau_pure", "ex8_2_tau_pure / tau1")),
            # the coupled capacity A for X: the coupled time, not pure diffusion
            _mistake("ex-08-2", ("sla.eigh(Kc, ex8_2_X,", "sla.eigh(Kc, A,")),
        ],
    },
    "ex-08-3": {
        "right": [
            ["lu = sla.lu_factor(A + dt * Kc)\n"
             "return sla.lu_solve(lu, A.dot(c))\n"],
            ["# the increment form: c_{n+1} = c_n − Δt (A + Δt K_c)⁻¹ K_c c_n\n"
             "return c - dt * np.linalg.solve(A + dt * Kc, Kc @ c)\n"],
        ],
        "wrong": [
            # A left out of the right-hand side
            _mistake("ex-08-3", ("A @ c", "c")),
            # the sign of the diffusion term
            _mistake("ex-08-3", ("A + dt * Kc", "A - dt * Kc")),
            # forward Euler
            ["return c - dt * sla.solve(A, Kc @ c, assume_a='pos')\n"],
        ],
    },
    "ex-08-4": {
        "right": [
            ["import sympy as sp\n"
             "ex8_4_predicted_ratio = sp.Integer(2)\n"
             "c1_ = full_x.c[1][free_c]\n"
             "L_ = np.linalg.cholesky(A)                           # A = L Lᵀ: a standard symmetric problem\n"
             "lam_, Q_ = np.linalg.eigh(sla.solve_triangular(L_, sla.solve_triangular(L_, Kc, lower=True).T,\n"
             "                                                lower=True))\n"
             "exact_c = sla.solve_triangular(L_.T, Q_ @ (np.exp(-lam_ * ex8_4_T) * (Q_.T @ (L_.T @ c1_))))\n"
             "uy_exact = mat.RT * (w @ exact_c)\n"
             "errs = []\n"
             "for n in ex8_4_N:                                     # march the steps themselves\n"
             "    lu = sla.lu_factor(A + ex8_4_T / n * Kc)\n"
             "    c = c1_.copy()\n"
             "    for _ in range(n):\n"
             "        c = sla.lu_solve(lu, A @ c)\n"
             "    errs.append(abs(mat.RT * (w @ c) - uy_exact))\n"
             "ex8_4_errors = list(errs)\n"
             "ex8_4_orders = [np.log(errs[k] / errs[k + 1]) / np.log(2) for k in range(3)]\n"
             "ex8_4_exact_excess = np.abs(uy_exact)\n"],
        ],
        "wrong": [
            # a second-order prediction
            _mistake("ex-08-4", ("ex8_4_predicted_ratio = 2.0", "ex8_4_predicted_ratio = 4.0")),
            # the modal amplitudes without A (V is A-orthonormal, not orthonormal)
            _mistake("ex-08-4", ("ex8_4_V.T @ (A @ full_x.c[1][free_c])", "ex8_4_V.T @ full_x.c[1][free_c]")),
            # the ratio of successive errors upside down
            _mistake("ex-08-4", ("ex8_4_errors[:-1] / ex8_4_errors[1:]", "ex8_4_errors[1:] / ex8_4_errors[:-1]")),
        ],
    },
}

#: the parts each wrong answer must lose, by the start of their titles (the others it keeps)
LOSES = {
    ("ex-08-1", 0): ["the undrained settlement", "the ratio"],
    ("ex-08-1", 1): ["the ratio"],
    ("ex-08-1", 2): ["the drained settlement", "the ratio"],
    ("ex-08-1", 3): ["the undrained settlement", "the ratio"],
    ("ex-08-2", 0): ["the continuum"],
    ("ex-08-2", 1): ["the storage"],
    ("ex-08-2", 2): ["the mesh's", "the storage"],
    ("ex-08-3", 0): None,
    ("ex-08-3", 1): None,
    ("ex-08-3", 2): None,
    ("ex-08-4", 0): ["the predicted ratio"],
    ("ex-08-4", 1): ["the deflection errors", "the exact deflection excess"],
    ("ex-08-4", 2): ["the observed orders"],
}

_GRADED: dict = {}


@pytest.fixture(scope="module")
def graded():
    """Every variant graded once per session."""
    if not _GRADED:
        with pytest.MonkeyPatch.context() as mp, threadpool_limits(1):   # one BLAS thread: shared cores
            mp.setenv("HYDROLAB_HEADLESS", "1")     # set for the grading only: a Voila server started
            _GRADED.update(grade(STEM, ANSWERS))    # later on this worker must open its widgets
    return _GRADED


@pytest.mark.parametrize("stem, exercise, kind, j", cases(STEM, ANSWERS))
def test_a_right_answer_gets_full_marks_and_a_wrong_one_loses_points_saying_why(graded, stem, exercise, kind, j):
    assert_fair(graded[exercise, kind, j], kind)


@pytest.mark.parametrize("exercise, j", sorted(LOSES))
def test_a_wrong_answer_loses_the_parts_of_its_mistake(graded, exercise, j):
    """Graded by parts: the mistake costs the parts it touches, and (where listed) no other."""
    _, _, shown = graded[exercise, "wrong", j]
    failed = [re.sub(r"^\s*failed\s+", "", line) for line in shown.splitlines() if line.strip().startswith("failed")]
    assert failed, shown
    if LOSES[exercise, j] is not None:
        assert all(any(f.startswith(p) for p in LOSES[exercise, j]) for f in failed), shown
        assert all(any(f.startswith(p) for f in failed) for p in LOSES[exercise, j]), shown


def test_every_exercise_has_a_right_and_two_wrong_answers_and_its_test_checks_by_parts():
    code = cells(STEM)
    exercises = {grade_id(c).rsplit("-", 1)[0] for c in code if c.metadata.get("nbgrader", {}).get("grade")}
    assert exercises == set(ANSWERS)
    for key, kinds in ANSWERS.items():
        assert len(kinds["right"]) >= 1 and len(kinds["wrong"]) >= 2, key
        test = next(c for c in code if grade_id(c) == f"{key}-test")
        parts = [float(p) for p in re.findall(r"checks\.part\(.+?,\s*([0-9.]+)\):", test.source)]
        assert len(parts) >= 2 and sum(parts) == test.metadata["nbgrader"]["points"], key
        assert test.source.rstrip().endswith("checks.score()"), key
