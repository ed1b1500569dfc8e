"""Fair grading of notebook 05's Exercises 5.1-5.5 by the notebook's own test cells, part by part
(5.6 has its own file, ``test_grading_variants_05.py``).

Right answers written differently get full marks: 5.1 from λ* = 2λμ/(λ + 2μ) unsimplified and C from
the Lamé constants as a nested list, 5.2 with ``leggauss`` and the inverse Jacobian, 5.3 with numpy
bools and another distortion of the patch, 5.4 with sympy numbers and the measured ratio to
extrapolate, 5.5 by counting neighbours row by row.  Plausible wrong answers lose points, each failed
part saying what was checked: plane strain's λ, the shear entry without its 1/2 (5.1); the Jacobian
transposed, det J left out (the rigid modes still pass), the shear row with its derivatives swapped
(5.2); Q9 and T6 predicted to fail, the body force and the flux with the wrong sign (5.3); the order
p for p + 1 (and the 64 × 64 error from it), the ratio inverted, the 64 × 64 error multiplied (5.4);
dim² for (dim + 1)², the end node of each row left out, nine neighbours for every node (5.5).

The exercises read Sections 1-4 and 6.1 and the spatial study of 6.4: the run keeps the cells up to
Exercise 5.3's test but Section 5's and Section 3's comparisons of all four elements (seconds of
sympy; 5.2 reads the exact Q4 matrices only), then 5.4's cells, with the spatial study (seconds per
element) replaced by its stored errors of u, so the grading runs in seconds.
"""
import re

import nbformat
import pytest
import scipy.linalg  # noqa: F401  (its BLAS loaded before threadpool_limits, so the limit holds for it)

import variants

try:
    from threadpoolctl import threadpool_limits
except ImportError:                                     # no threadpoolctl: BLAS as it is
    import contextlib

    def threadpool_limits(n):
        return contextlib.nullcontext()

from variants import assert_fair, cases, grade, grade_id, one_mistake, solution

STEM = "05_fe_2d"
OWN_FILE = {"ex-05-6"}                      # graded in test_grading_variants_05.py

pytestmark = pytest.mark.xdist_group(f"notebook-{STEM}")

S1, = solution(STEM, "ex-05-1")
S2, = solution(STEM, "ex-05-2")
S3_PREDICT, S3_PATCH = solution(STEM, "ex-05-3")
S4, = solution(STEM, "ex-05-4")
S5, = solution(STEM, "ex-05-5")

RIGHT_1 = ("ex5_1_lam_star_E = 2 * lam_E * mu_E / (lam_E + 2 * mu_E)    # 2λμ/(λ + 2μ), unsimplified\n"
           "l_, m_ = mat.lam, mat.mu\n"
           "ls_ = 2 * l_ * m_ / (l_ + 2 * m_)\n"
           "ex5_1_C_stress = [[ls_ + 2 * m_, ls_, 0.0], [ls_, ls_ + 2 * m_, 0.0], [0.0, 0.0, m_]]\n")

RIGHT_2 = ("pts, wts = np.polynomial.legendre.leggauss(2)\n"
           "corner = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], dtype=float)\n"
           "K = np.zeros((8, 8))\n"
           "for p, wp in zip(pts, wts):\n"
           "    for q, wq in zip(pts, wts):\n"
           "        dN = np.stack([corner[:, 0] * (1 + corner[:, 1] * q) / 4,\n"
           "                       corner[:, 1] * (1 + corner[:, 0] * p) / 4])\n"
           "        J = dN @ np.asarray(coords, dtype=float)\n"
           "        detJ = J[0, 0] * J[1, 1] - J[0, 1] * J[1, 0]\n"
           "        gx, gy = np.linalg.inv(J) @ dN\n"
           "        B = np.zeros((3, 8))\n"
           "        for a in range(4):\n"
           "            B[:, 2 * a:2 * a + 2] = [[gx[a], 0.0], [0.0, gy[a]], [gy[a], gx[a]]]\n"
           "        K += wp * wq * detJ * (B.T @ C @ B)\n"
           "return K\n")

RIGHT_3_PREDICT = 'ex5_3_prediction = dict(zip(("t6", "t3", "q9"), np.ones(3, dtype=bool)))   # numpy bools\n'
RIGHT_3_PATCH = one_mistake(
    S3_PATCH,
    ("np.random.default_rng(seed).uniform(-0.1, 0.1, (inner.size, 2))",
     "0.08 * np.sin(7.0 * np.arange(2 * inner.size) + seed).reshape(-1, 2)"),
    ("*_, (_, s_end) = integrate(prob, np.linspace(0.0, 2e3, 4), \"backward-euler\")",
     "s_end = list(integrate(prob, [0.0, 2e3 / 3, 4e3 / 3, 2e3], \"backward-euler\"))[-1][1]"))

RIGHT_4 = ("ex5_4_predicted_q4, ex5_4_predicted_q9 = sp.Integer(2) ** 2, sp.Integer(2) ** 3\n"
           "ex5_4_measured_q4 = np.divide(*space_2d['q4']['err_u'][-2:])\n"
           "ex5_4_measured_q9 = np.divide(*space_2d['q9']['err_u'][-2:])\n"
           "ex5_4_err_q4_64 = space_2d['q4']['err_u'][-1] / ex5_4_measured_q4   # measured ratio\n")

RIGHT_5 = ("def ex5_5_plan_nnz(nx, ny):\n"
           "    # per row of n + 1 nodes: the neighbours along it (itself included), then x times y\n"
           "    row = lambda n: sum(1 + (i > 0) + (i < n) for i in range(n + 1))\n"
           "    return (2 + 1) ** 2 * row(nx) * row(ny)\n")

ANSWERS = {
    "ex-05-1": {"right": [[S1], [RIGHT_1]],
                "wrong": [[one_mistake(S1, ("lam_star.subs", "lam.subs"))],
                          [one_mistake(S1, ("(1 - mat.nu) / 2]", "(1 - mat.nu)]"))]]},
    "ex-05-2": {"right": [[S2], [RIGHT_2]],
                "wrong": [[one_mistake(S2, ("np.linalg.solve(J, dN)", "np.linalg.solve(J.T, dN)"))],
                          [one_mistake(S2, (" * np.linalg.det(J)", ""))],
                          [one_mistake(S2, ("B[2, 0::2], B[2, 1::2] = dNdx[1], dNdx[0]",
                                            "B[2, 0::2], B[2, 1::2] = dNdx[0], dNdx[1]"))]]},
    "ex-05-3": {"right": [[S3_PREDICT, S3_PATCH], [RIGHT_3_PREDICT, RIGHT_3_PATCH]],
                "wrong": [[one_mistake(S3_PREDICT, ('{"q9": True, "t3": True, "t6": True}',
                                                    '{"q9": False, "t3": True, "t6": False}')), S3_PATCH],
                          [S3_PREDICT, one_mistake(S3_PATCH, ("np.tile(-mat.chi", "np.tile(mat.chi"))],
                          [S3_PREDICT, one_mistake(S3_PATCH, ('flux("right", -mat.D', 'flux("right", mat.D'))]]},
    "ex-05-4": {"right": [[S4], [RIGHT_4]],
                "wrong": [[one_mistake(S4, ("2.0**2, 2.0**3", "2.0**1, 2.0**2"))],
                          [one_mistake(S4, ('space_2d["q4"]["err_u"][-2] / space_2d["q4"]["err_u"][-1]',
                                            'space_2d["q4"]["err_u"][-1] / space_2d["q4"]["err_u"][-2]'))],
                          [one_mistake(S4, ("/ ex5_4_predicted_q4", "* ex5_4_predicted_q4"))]]},
    "ex-05-5": {"right": [[S5], [RIGHT_5]],
                "wrong": [[one_mistake(S5, ("9 * (3", "4 * (3"))],
                          [one_mistake(S5, ("(3 * nx + 1) * (3 * ny + 1)", "(3 * nx) * (3 * ny)"))],
                          [one_mistake(S5, ("9 * (3 * nx + 1) * (3 * ny + 1)", "9 * 9 * (nx + 1) * (ny + 1)"))]]},
}

#: the score of each wrong answer: the parts of its mistake lost, the others kept
WRONG_SCORES = {
    ("ex-05-1", 0): 0.5, ("ex-05-1", 1): 0.5,
    ("ex-05-2", 0): 1.0, ("ex-05-2", 1): 0.5, ("ex-05-2", 2): 0.0,
    ("ex-05-3", 0): 1.5, ("ex-05-3", 1): 0.5, ("ex-05-3", 2): 0.5,
    ("ex-05-4", 0): 0.5, ("ex-05-4", 1): 0.5, ("ex-05-4", 2): 0.75,
    ("ex-05-5", 0): 0.0, ("ex-05-5", 1): 0.0, ("ex-05-5", 2): 0.0,
}

#: the errors of u of the spatial study of Section 6.4 (the notebook's stored run): a stand-in for
#: verify.plane_spatial_study, which takes seconds per element
SPACE_2D = {"q4": [0.016245894106854664, 0.0041015215861823695, 0.0010275037740857605],
            "q9": [0.0028503915868805666, 0.00035249895446950904, 4.4047664279995526e-05]}


#: Section 3's cells that compare all four elements (seconds of sympy) and are read by no exercise; 5.2
#: reads the exact Q4 matrices only, built as the notebook builds them
SKIP = ("q4_symbolic = dp.rectangle_integrals", "kernel_rel[(name, kind)] =", "print(f\"{name:4}\" + \"\".join(",
        "invariants[name] = ")
EXACT = "exact = {name: exact_element_matrices(name, A_CELL, B_CELL, C_EXACT) for name in dp.NODES}"
SKETCH = {EXACT: nbformat.v4.new_code_cell('exact = {"q4": exact_element_matrices("q4", A_CELL, B_CELL, C_EXACT)}')}


def _key(cell) -> str:
    return EXACT if EXACT in cell.source else cell.source


def needed() -> list:
    """The code cells up to Exercise 5.3's test but Section 5's, the stand-in study, and Exercise 5.4's
    cells."""
    code = [SKETCH.get(_key(c), c) for c in variants.cells(STEM, sections={1, 2, 3, 4, 6})
            if not any(k in c.source for k in SKIP)]
    ids = [grade_id(c) for c in code]
    upto = ids.index("ex-05-3-test")
    study = nbformat.v4.new_code_cell(f"space_2d = {{el: {{'err_u': e}} for el, e in {SPACE_2D!r}.items()}}")
    return code[:upto + 1] + [study] + [c for c in code if grade_id(c).startswith("ex-05-4")]


_GRADED: dict = {}


@pytest.fixture
def graded(monkeypatch):
    """The answers of 5.1-5.5 graded once per test session, on the cells they need."""
    monkeypatch.setenv("HYDROLAB_HEADLESS", "1")
    if not _GRADED:
        cells_needed = needed()
        with threadpool_limits(1):                      # one BLAS thread: the cores are shared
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
    assert exercises - OWN_FILE == set(ANSWERS)
    assert all(len(v["right"]) >= 1 and len(v["wrong"]) >= 2 for v in ANSWERS.values())
    assert set(WRONG_SCORES) == {(k, j) for k, v in ANSWERS.items() for j in range(len(v["wrong"]))}
    for c in tests:
        parts = [float(p) for p in re.findall(r'checks\.part\(.*?,\s*([0-9.]+)\):', c.source)]
        assert "Checks(" in c.source and c.source.rstrip().endswith("checks.score()"), grade_id(c)
        if grade_id(c) == "ex-05-3-test":               # three parts in one loop of 0.5 each
            parts += 2 * [0.5]
        assert abs(sum(parts) - c.metadata["nbgrader"]["points"]) < 1e-12, (grade_id(c), parts)


def test_every_assert_of_the_test_cells_says_what_it_checked():
    import ast
    nb = nbformat.read(variants.NOTEBOOKS / f"{STEM}.ipynb", as_version=4)
    for c in nb.cells:
        if grade_id(c).rsplit("-", 1)[0] in ANSWERS and c.metadata["nbgrader"].get("grade"):
            asserts = [n for n in ast.walk(ast.parse(c.source)) if isinstance(n, ast.Assert)]
            assert asserts and all(a.msg is not None for a in asserts), grade_id(c)
