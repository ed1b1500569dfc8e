"""Fair grading of notebook 03's exercises (the weak form), answer by answer, with the course's
grader of answer variants (``tests/variants.py``): the notebook's cells run in this process, in
order, up to the last exercise; at each answer cell every variant replaces the solution regions
in a copy of the namespace and is graded by the instructor's test cell, hidden checks included.
Each right answer, written differently from the solution, gets full marks; each plausible wrong
one loses points, every failed part saying what was checked.  The wrong ones are the notebook's
own solution with one mistake each (``one_mistake``), so they follow the solution as it changes.

3.1 (a boundary term by hand): right are a prediction in a symbol of one's own with the test
function written as a cosine, and one computed with limits and integrals by hand, the prediction
a float times L; wrong are the derivative of g taken without its 1/L, the boundary term with the
wrong sign, and a test function that vanishes at both ends.  3.2 (a graded diffusivity): right is
the volume term written out by hand and the boundary term summed over the ends with the outward
normal; wrong are the printed minus sign of the diffusion term, the end x = 0 left out, and no
integration by parts at all.  3.3 (the printed spectrum): right are a sympy sign and a sympy
limit for the prediction, the eigenvalues from ``np.linalg.eigvals``; wrong are the printed sign,
the continuum's D(π/h)² for the mesh limit and the derived K_c's spectrum.  3.4 (a mass-transfer
condition): right are the transfer term added as an outer product and a stepper factorising once
with ``lu_factor``; wrong are k_t with the wrong sign in K or in F, X left out of the right-hand
side and the initial state left out of the states.

The notebook's headings are not numbered sections, so ``grade`` is given the cells the exercises
need instead (:func:`needed`): every cell that binds a name an exercise cell, a variant or a kept
cell reads.  The sympy checks of the concrete integrations by parts and of the divergence
theorem on a rectangle (the slowest cells, read only by the final Checks) are left out.
"""
import re

import nbformat
import pytest

import variants
from unanswered import statements
from variants import NOTEBOOKS, assert_fair, cases, grade, grade_id, one_mistake, solution, with_regions

STEM = "03_weak_form"
pytestmark = pytest.mark.xdist_group(f"notebook-{STEM}")

S31, = solution(STEM, "ex-03-1")
S32, = solution(STEM, "ex-03-2")
S33, = solution(STEM, "ex-03-3")
ROBIN, STEPS = solution(STEM, "ex-03-4")

ANSWERS_03 = {
    "ex-03-1": {
        "right": ['ell = sp.Symbol("ell", positive=True)              # a length symbol of my own\n'
                  "ex3_1_predicted = sp.sin(sp.pi / 2) * 3 * ell**2 / ell   # w(L) g'(L); w(0) = 0\n"
                  "ex3_1_gap, ex3_1_boundary = by_parts_gap(sp.cos(sp.pi / 2 - sp.pi * x / (2 * L)), x**3 / L, 0, L)\n",
                  "w_, g_ = sp.sin(sp.pi * x / (2 * L)), x**3 / L\n"
                  "ex3_1_boundary = sp.limit(w_ * g_.diff(x), x, L) - sp.limit(w_ * g_.diff(x), x, 0)\n"
                  "ex3_1_gap = (sp.integrate(w_ * g_.diff(x, 2), (x, 0, L)) - ex3_1_boundary\n"
                  "             + sp.integrate(w_.diff(x) * g_.diff(x), (x, 0, L)))\n"
                  "ex3_1_predicted = 3.0 * L\n"],
        "wrong": [one_mistake(S31, ("= 3 * L ", "= 3 * L**2 ")),               # g' = 3x², the 1/L lost
                  one_mistake(S31, ("= 3 * L ", "= -3 * L ")),                 # the ends' signs swapped
                  one_mistake(S31, ("sp.pi * x / (2 * L)", "sp.pi * x / L"))],  # w = 0 at both ends
    },
    "ex-03-2": {
        "right": ["ex3_2_volume = (c0 * dc * sp.diff(u, x, t) + dc * sp.diff(c, t)\n"
                  "                + ex3_2_Dx * sp.diff(dc, x) * sp.diff(c, x))       # by hand\n"
                  "ex3_2_boundary = sum(n * (dc * ex3_2_J).subs(x, end) for n, end in ((1, L), (-1, 0)))\n"],
        "wrong": [one_mistake(S32, ("+ ex3_2_vol)", "- ex3_2_vol)")),          # the printed sign of (27)
                  S32 + "ex3_2_boundary = (dc * ex3_2_J).subs(x, L)        # as if dc(0) = 0\n",
                  "ex3_2_volume = sp.expand(dc * ex3_2_r)                  # not integrated by parts\n"
                  "ex3_2_boundary = 0\n"],
    },
    "ex-03-3": {
        "right": ["ex3_3_sign = sp.Integer(1)\n"
                  'th = sp.Symbol("theta")\n'
                  "h_ = L_half / ex3_3_n\n"
                  "ex3_3_predicted_max = sp.limit(6 * swelling.D / h_**2 * (1 - sp.cos(th)) / (2 + sp.cos(th)), th, sp.pi)\n"
                  "K_, X_, _ = line_matrices(ex3_3_n, L_half, swelling.D)\n"
                  "ex3_3_printed = np.sort(np.linalg.eigvals(np.linalg.solve(X_, K_)).real)   # -X^-1 K_c, K_c = -K\n"],
        "wrong": [one_mistake(S33, ("ex3_3_sign = +1", "ex3_3_sign = -1")),   # the printed sign
                  one_mistake(S33, ("12 * swelling.D / ex3_3_h**2", "swelling.D * (np.pi / ex3_3_h)**2")),
                  one_mistake(S33, ("sla.eigh(-ex3_3_K", "sla.eigh(ex3_3_K"))],  # the derived spectrum
    },
    "ex-03-4": {
        "right": [["K, X = neumann_matrices(n_el, length, diffusivity)\n"
                   "e_L = np.eye(n_el + 1)[-1]                         # N_c at x = L\n"
                   "return K + k_t * np.outer(e_L, e_L), X, k_t * c_e * e_L\n",
                   "lu = sla.lu_factor(X + dt * K)                     # factorised once\n"
                   "out = np.empty((n_steps + 1, len(c_init)))\n"
                   "out[0] = c_init\n"
                   "for n in range(n_steps):\n"
                   "    out[n + 1] = sla.lu_solve(lu, X @ out[n] + dt * F)\n"
                   "return out\n"]],
        "wrong": [[one_mistake(ROBIN, ("K[-1, -1] += k_t", "K[-1, -1] -= k_t")), STEPS],
                  [one_mistake(ROBIN, ("F[-1] = k_t * c_e", "F[-1] = -k_t * c_e")), STEPS],
                  [ROBIN, one_mistake(STEPS, ("X @ states[-1] + dt * F", "states[-1] + dt * F"))],
                  [ROBIN, one_mistake(STEPS, ("return np.array(states)", "return np.array(states[1:])"))]],
    },
}

#: {(exercise, wrong variant): the score it gets}: each mistake costs its own part(s) only
WRONG_SCORES = {("ex-03-1", 0): 0.5, ("ex-03-1", 1): 0.5, ("ex-03-1", 2): 0.75,
                ("ex-03-2", 0): 1.0, ("ex-03-2", 1): 1.0, ("ex-03-2", 2): 0.0,
                ("ex-03-3", 0): 1.5, ("ex-03-3", 1): 1.5, ("ex-03-3", 2): 1.0,
                ("ex-03-4", 0): 1.0, ("ex-03-4", 1): 1.0, ("ex-03-4", 2): 2.0, ("ex-03-4", 3): 2.0}



def _reads_and_binds(source: str) -> tuple[set, set]:
    found = statements(source)
    return (set().union(*(s.reads for s in found)),
            set().union(*(s.binds | s.touches for s in found)))


def needed(stem: str = STEM, answers: dict = ANSWERS_03) -> list:
    """The code cells of ``stem`` up to its last exercise graded that the exercises need: their
    answer and test cells, and, walking back, each cell that binds (or changes) a name read by an
    exercise cell, by a variant of its answer or by a cell kept so far."""
    code = variants.cells(stem)
    key = lambda c: grade_id(c).rsplit("-", 1)[0]
    last = max(k for k, c in enumerate(code) if key(c) in answers)
    code = code[:last + 1]
    wanted, keep = set(), [False] * len(code)
    for k in reversed(range(len(code))):
        cell = code[k]
        reads, binds = _reads_and_binds(cell.source)
        if key(cell) in answers and cell.metadata["nbgrader"].get("solution"):
            for kinds in answers[key(cell)].values():
                for regions in kinds:
                    reads |= _reads_and_binds(with_regions(cell.source, regions))[0]
        if grade_id(cell) or binds & wanted:
            keep[k] = True
            wanted |= reads
    return [c for c, kept in zip(code, keep) if kept]


_GRADED: dict = {}


@pytest.fixture
def graded(monkeypatch):
    """The answers of notebook 03 graded once per test session, on the cells they need."""
    monkeypatch.setenv("HYDROLAB_HEADLESS", "1")
    if not _GRADED:
        cells_needed = needed()
        _GRADED.update(grade(STEM, ANSWERS_03, code=cells_needed))
    return _GRADED


@pytest.mark.parametrize("stem, key, kind, j", [
    pytest.param(*case, id=f"{case[1]}-{case[2]}{case[3]}") for case in cases(STEM, ANSWERS_03)])
def test_a_right_answer_gets_full_marks_and_a_wrong_one_loses_points_saying_why(graded, stem, key, kind, j):
    assert_fair(graded[key, kind, j], kind)
    if kind == "right":                 # its answer cell runs through too (its print lines included)
        assert "answer cell:" not in graded[key, kind, j][2], graded[key, kind, j][2]


@pytest.mark.parametrize("key, j", sorted(WRONG_SCORES), ids=lambda v: str(v))
def test_a_wrong_answer_loses_the_parts_it_gets_wrong_and_keeps_the_others(graded, key, j):
    score, _, shown = graded[key, "wrong", j]
    assert score == WRONG_SCORES[key, j], shown


def test_the_student_version_of_each_function_of_3_4_is_graded_on_its_own(graded):
    """A wrong stepper costs the stepper's part only: the Robin matrices are checked without it,
    and the stepper is given matrices of its own, not the student's ex3_4_robin."""
    for j in (2, 3):
        shown = graded["ex-03-4", "wrong", j][2]
        failed = [line for line in shown.splitlines() if line.strip().startswith("failed")]
        assert len(failed) == 1 and "ex3_4_backward_euler" in failed[0], shown
    for j in (0, 1):
        shown = graded["ex-03-4", "wrong", j][2]
        assert re.search(r"passed  ex3_4_backward_euler", shown), shown


def test_every_exercise_of_03_is_graded_by_parts_and_has_a_right_variant_and_two_wrong_ones():
    nb = nbformat.read(NOTEBOOKS / f"{STEM}.ipynb", as_version=4)
    exercises = {c.metadata["nbgrader"]["grade_id"].rsplit("-", 1)[0] for c in nb.cells
                 if c.metadata.get("nbgrader", {}).get("grade")}
    by_parts = {c.metadata["nbgrader"]["grade_id"].rsplit("-", 1)[0] for c in nb.cells
                if c.metadata.get("nbgrader", {}).get("grade") and "Checks(" in c.source
                and c.source.rstrip().endswith("checks.score()")}
    assert exercises == by_parts == set(ANSWERS_03)
    assert all(len(v["right"]) >= 1 and len(v["wrong"]) >= 2 for v in ANSWERS_03.values())
    assert set(WRONG_SCORES) == {(k, j) for k, v in ANSWERS_03.items() for j in range(len(v["wrong"]))}


def test_the_cells_left_out_are_slow_checks_no_exercise_needs():
    """Every exercise cell is kept; the cells left out include the slow sympy checks read only
    by the final Checks (the concrete integrations by parts, the divergence theorem)."""
    kept = {c.id for c in needed()}
    code = variants.cells(STEM)
    code = code[:max(k for k, c in enumerate(code) if grade_id(c)) + 1]
    assert {c.id for c in code if grade_id(c)} <= kept
    left_out = [c.source.splitlines()[0] for c in code if c.id not in kept]
    assert any(line.startswith("examples = [") for line in left_out), left_out
    assert any("divergence theorem" in line for line in left_out), left_out
