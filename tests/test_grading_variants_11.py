"""Fair grading of notebook 11's exercises, part by part, with the shared grader of
``tests/variants.py``: the notebook's code cells run in this process, in order; at each answer
cell every variant replaces the solution regions in a copy of the namespace and is graded by the
instructor's test cell (hidden checks included).  Two runs: 11.1-11.3 with the set-up and
Sections 1 and 2, stopped after 11.3; 11.4 with the set-up and Section 7, stopped after 11.4 (the
exercises read nothing of the other sections, nor of the expensive cells after them).

Each exercise has a right answer written differently from the solution, which must get full
marks: 11.1 typed by hand in symbols of the student's own, the flip step a sympy number from
``eigvalsh``; 11.2 solved from the element step matrices in sympy (``sp.Max``), the minima from
``integrate`` itself; 11.3 the threshold found with ``brentq``, the window's end read off the
assembled diagonals; 11.4 the prediction from Section 7's series, the miss as 1 − min c/c_b.  And
plausible wrong answers, the solution with one mistake each, which must lose points, each failed
part saying why; ``EXPECTED`` holds the score each one gets, so a mistake costs its own parts only.
"""
import re

import nbformat
import pytest

from variants import NOTEBOOKS, assert_fair, cases, grade, grade_id, one_mistake, solution

STEM = "11_stability"
#: the sections each group of exercises needs, graded in runs of their own: ``grade`` stops after
#: the last exercise it grades, so 11.1-11.3 stop in Section 2 (before what lumping costs), and
#: 11.4 needs only Section 7 up to its answer (before the 10,000 steps)
SECTIONS = {("ex-11-1", "ex-11-2", "ex-11-3"): {1, 2}, ("ex-11-4",): {7}}

pytestmark = pytest.mark.xdist_group(f"notebook-{STEM}")

S1, = solution(STEM, "ex-11-1")
S2, = solution(STEM, "ex-11-2")
S3a, S3b, S3c = solution(STEM, "ex-11-3")
S4, = solution(STEM, "ex-11-4")

RIGHT_1 = (
    'zz, theta = sp.symbols("z theta")                 # symbols of my own, no assumptions\n'
    "ex11_1_g = (1 - (1 - theta) * zz) / (1 + theta * zz)\n"
    "ex11_1_z_negative = 1 / (1 - theta)\n"
    "ex11_1_dt_flip = sp.Integer(2) / sp.Float(sla.eigvalsh(K20, A20).max())\n")
RIGHT_2 = (
    "ex11_2_bounds = {}\n"
    'for conv in ("swelling", "printed"):\n'
    "    m_ = Material(convention=conv)\n"
    "    vals = {h_: H, D_: m_.D, a_: -m_.chi * m_.RTc0 / m_.oedometric, th_: 1}\n"
    '    for cap in ("consistent", "lumped"):\n'
    "        zero = sp.solve(sp.expand(step_e[cap][0, 1]), dt_)[0]     # the off-diagonal's zero\n"
    "        ex11_2_bounds[conv, cap] = sp.Max(0, zero.subs(vals) / (H**2 / m_.D))\n"
    "q = layer(mat, L, N_EL, c_b=C_B)\n"
    "ex11_2_min = {}\n"
    'for cap in ("lumped", "consistent"):\n'
    "    with warnings.catch_warnings():\n"
    '        warnings.simplefilter("ignore")\n'
    '        *_, (t_end, state) = integrate(q, np.array([0.0, 0.2]) * H2D, scheme="backward-euler", capacity=cap)\n'
    "    ex11_2_min[cap] = np.min(state.c) / C_B\n")
RIGHT_3 = [
    "ex11_3_predicted = sp.solve(sp.expand(step_e['consistent'][0, 1]), dt_)[0].subs(\n"
    "    {h_: H, D_: mat.D, a_: A_COUP, th_: sp.Rational(1, 2)})\n",
    "with warnings.catch_warnings():\n"
    '    warnings.simplefilter("ignore")\n'
    '    steps = list(integrate(layer(mat, L, N_EL, c_b=C_B), np.array([0.0, dt]), scheme="crank-nicolson"))\n'
    "return float(np.min(steps[-1][1].c)) / C_B\n",
    "from scipy.optimize import brentq\n"
    "ex11_3_found = brentq(lambda dt: ex11_3_first_min(dt) + 1e-9, 0.01 * H2D, 1.0 * H2D, xtol=1e-13 * H2D)\n"
    "A_, K_ = reduced(p2)                               # the assembled diagonals, u eliminated\n"
    "ex11_3_upper = np.min(np.diag(A_) / ((1 - 0.5) * np.diag(K_)))\n"
    "mid_ = np.sqrt(ex11_3_found * ex11_3_upper)\n"
    'levels = [s.c / C_B for s in states_of(p2, mid_ * np.arange(31), scheme="crank-nicolson")]\n'
    "ex11_3_extremes = [min(v.min() for v in levels), max(v.max() for v in levels) - 1]\n",
]
RIGHT_4 = (
    "ex11_4_predicted = c_err.subs({eps_: 1 / sp.Float(ex11_4_dt), Ss: S_SW, Ls: L, Ds: mat.D})   # Section 7's series\n"
    "with warnings.catch_warnings():\n"
    '    warnings.simplefilter("ignore")\n'
    "    *_, (_, last) = integrate(layer(mat, L, 8, 'line3', c_b=C_B), [0.0, ex11_4_dt])\n"
    "ex11_4_measured = 1 - last.c.min() / C_B\n")

#: {exercise: {name: (the variant's regions, the score it must get)}}
WRONG = {
    "ex-11-1": {
        "θ on the wrong time level": (
            [one_mistake(S1, ("th * y1 + (1 - th) * 1", "(1 - th) * y1 + th * 1"))], 0.5),
        "the flip step from Fried's 12 D/h², not the layer's λ_max": (
            [one_mistake(S1, ("/ lam.max()", "/ (12 / H2D)"))], 1.5),
        "the lowest mode instead of the highest": (
            [one_mistake(S1, ("lam.max()", "lam.min()"))], 1.5),
        "the diffusion with the wrong sign": (
            [one_mistake(S1, ("y1 - 1, -z", "y1 - 1, z"))], 0.0),
    },
    "ex-11-2": {
        "the printed lumped bound left negative (no max with 0)": (
            [one_mistake(S2, ("max(0.0, a_conv / 4)", "a_conv / 4"))], 1.5),
        "the coupling number with the other sign": (
            [one_mistake(S2, ("a_conv = -m_.chi", "a_conv = m_.chi"))], 0.75),
        "Crank–Nicolson's bound (θ = 1/2) for backward Euler": (
            [one_mistake(S2, ("1 / 6 + a_conv / 4", "2 * (1 / 6 + a_conv / 4)"))], 0.75),
        "the step in seconds, not in units of h²/D": (
            [one_mistake(S2, ("first_min(0.2 * H2D, cap)", "first_min(0.2, cap)"))], 1.25),
    },
    "ex-11-3": {
        "the backward-Euler bound predicted (θ left out)": (
            [one_mistake(S3a, ("0.5 * mat.D", "mat.D")), S3b, S3c], 2.5),
        "a backward-Euler step in ex11_3_first_min": (
            [S3a, one_mistake(S3b, ('scheme="crank-nicolson"', 'scheme="backward-euler"')), S3c], 1.0),
        "the window's end without the coupling's a/4": (
            [S3a, S3b, one_mistake(S3c, ("(1 / 3 + A_COUP / 4)", "(1 / 3)"))], 2.5),
        "max c/c_b instead of max c/c_b − 1": (
            [S3a, S3b, one_mistake(S3c, ("c_win.max() / C_B - 1", "c_win.max() / C_B"))], 2.5),
    },
    "ex-11-4": {
        "the storage S left out of the miss": (
            [one_mistake(S4, ("S_SW * L**2", "L**2"))], 0.5),
        "the factor 2 dropped": (
            [one_mistake(S4, ("(2 * mat.D * ex11_4_dt)", "(mat.D * ex11_4_dt)"))], 0.5),
        "a Crank–Nicolson step measured": (
            [one_mistake(S4, ('scheme="backward-euler"', 'scheme="crank-nicolson"'))], 0.5),
    },
}
RIGHT = {"ex-11-1": [[RIGHT_1]], "ex-11-2": [[RIGHT_2]], "ex-11-3": [RIGHT_3], "ex-11-4": [[RIGHT_4]]}
ANSWERS = {ex: {"right": RIGHT[ex], "wrong": [regions for regions, _ in WRONG[ex].values()]} for ex in RIGHT}
EXPECTED = {(ex, "wrong", j): score for ex, named in WRONG.items() for j, (_, score) in enumerate(named.values())}

_GRADED: dict = {}


@pytest.fixture(scope="module")
def graded():
    """Every variant graded once per session, headless, on one BLAS thread (matrices of a few
    dozen unknowns: more threads only contend on shared cores)."""
    if not _GRADED:
        from threadpoolctl import threadpool_limits
        mp = pytest.MonkeyPatch()
        mp.setenv("HYDROLAB_HEADLESS", "1")
        try:
            with threadpool_limits(1):
                for group, sections in SECTIONS.items():
                    _GRADED.update(grade(STEM, {ex: ANSWERS[ex] for ex in group}, sections=sections))
        finally:
            mp.undo()
    return _GRADED


@pytest.mark.parametrize("stem, exercise, kind, j", cases(STEM, ANSWERS))
def test_a_right_answer_gets_full_marks_and_a_wrong_one_loses_points_saying_why(graded, stem, exercise, kind, j):
    result = graded[exercise, kind, j]
    assert_fair(result, kind)
    if kind == "wrong":                      # and it loses what its mistake costs, no more
        assert result[0] == EXPECTED[exercise, kind, j], result[2]


def test_every_exercise_of_the_notebook_has_right_and_wrong_variants():
    nb = nbformat.read(NOTEBOOKS / f"{STEM}.ipynb", as_version=4)
    tested = {re.sub(r"-test$", "", grade_id(c)) for c in nb.cells
              if c.cell_type == "code" and c.metadata.get("nbgrader", {}).get("grade")}
    assert tested == set(ANSWERS) == {ex for group in SECTIONS for ex in group}
    assert all(len(v["right"]) >= 1 and len(v["wrong"]) >= 2 for v in ANSWERS.values())
