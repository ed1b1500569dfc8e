"""Fair grading of notebook 13's exercises 13.1, 13.3, 13.4, 13.5 and 13.6, part by part, with the
course's grader of answer variants (``tests/variants.py``; 13.2 is graded in
``tests/test_grading_variants.py``): each right answer written differently from the solution gets
full marks, and plausible wrong answers lose points, each failed part saying what was checked.

The notebook's set-up runs, then only the exercises' own cells: none of them reads the
verification, the rung-2 swelling or the map's figure.  13.5 reads the runs of Section 5
(``ladder_runs``), which take about 20 s; here they stand in as Example 4's run on rung 1 with
fewer, longer steps: a closed plate keeps its content on any grid, and the test cell's reference
is computed from the same runs.  13.6 reads Section 5b's undrained runs of Example 4
(``undrained4``, about 12 s); they stand in as the linear and rung-2 runs on 8 geometric steps:
the start, where the answer lies, is the same on any grid, and the test cell's reference is
computed from the same runs.  13.3's consolidation runs are remembered by load, so a load the
answers and the hidden check share runs once.

13.1 (the linearised potential's error): right is the error written with ``sp.Rational`` over a
symbol of another name, its root found by bisection; wrong are the error relative to the linear
term, the inverse ratio (the sign), and the root of 50 %.  13.3 (the exponent): right are loads
given as a list in descending order and a fit by ``np.polyfit``; wrong are the absolute
difference's exponent (the relative one times s), a load above 0.02, and the differences in u.
13.4 (the map for a 2D scene): right is the crossing interpolated by hand and a verdict as numpy's
bool; wrong are the 5 % crossing, c's difference alone, the 1D estimate, and the 10 % rule.
13.5 (the content kept): right is the content summed by hand, (c0 + c)(1 + ε_v) over the lumped
capacity; wrong are the two drifts swapped, the linear run in place of rung 1's, and the drift of
the first step only.  13.6 (where the linear plate errs most): right is the same found from the
probes' arrays, the node of the largest gap first and its time after, the place as a list; wrong
are the absolute difference of c (mol/m³, not a fraction), the difference at the last time only,
the difference relative to rung 2's largest |c|, the probe of the smallest difference, the
difference of the displacements' lengths in place of the length of their difference, and the
node's own coordinates in place of its distances from the end and the mid-height line.
"""

import nbformat
import pytest

import variants
from hydrolab.verify import validity
from variants import assert_fair, cases, grade, one_mistake, solution

STEM = "13_linear_validity"
pytestmark = pytest.mark.xdist_group(f"notebook-{STEM}")

_S1, _S3, _S4, _S5, _S6 = (solution(STEM, f"ex-13-{k}")[0] for k in (1, 3, 4, 5, 6))

ANSWERS_13 = {
    "ex-13-1": {
        "right": ["r = sp.Symbol('r', positive=True)\n"
                  "ex13_1_error = (r - sp.log(1 + r)) / sp.log(1 + r)\n"
                  "from scipy.optimize import bisect\n"
                  "ex13_1_x5 = bisect(lambda v: float(ex13_1_error.subs(r, v)) - 0.05, 0.01, 0.5, xtol=1e-14)\n"],
        "wrong": [one_mistake(_S1, ("x / sp.log(1 + x) - 1", "1 - sp.log(1 + x) / x")),     # relative to RT c/c0
                  one_mistake(_S1, ("x / sp.log(1 + x) - 1", "sp.log(1 + x) / x - 1"),      # the ratio inverted
                              ("ex13_1_error - sp.Rational(5, 100)", "ex13_1_error + sp.Rational(5, 100)")),
                  one_mistake(_S1, ("sp.Rational(5, 100), x, 0.1", "sp.Rational(5, 10), x, 1.0"))]},   # 50 %
    "ex-13-3": {
        "right": ["ex13_3_loads = [0.02, 0.012, 0.004]\n"
                  "ex13_3_diffs = np.array([validity.difference(validity.scene('consolidation', s), "
                  "validity.times())['c'] for s in ex13_3_loads])\n"
                  "ex13_3_exponent = np.polyfit(np.log(ex13_3_loads), np.log(ex13_3_diffs), 1)[0]\n"],
        "wrong": [one_mistake(_S3, ("fit_rate(ex13_3_loads, ex13_3_diffs)",                 # absolute, not relative
                                    "fit_rate(ex13_3_loads, ex13_3_loads * np.array(ex13_3_diffs))")),
                  one_mistake(_S3, ("[0.005, 0.01, 0.02]", "[0.01, 0.02, 0.04]")),           # a load too large
                  one_mistake(_S3, ('validity.times())["c"]', 'validity.times())["u"]'))]},  # u's difference
    "ex-13-4": {
        "right": ["lo = np.log([q['load'] for q in MAP['plate']])\n"
                  "ld = np.log([max(q['u'], q['c']) for q in MAP['plate']])\n"
                  "k = int(np.argmax(ld >= np.log(0.1)))\n"
                  "ex13_4_load10 = float(np.exp(lo[k - 1] + (np.log(0.1) - ld[k - 1]) * (lo[k] - lo[k - 1]) / (ld[k] - ld[k - 1])))\n"
                  "ex13_4_example1 = estimate(100 / Material().c0, 0, dim=2)[0]\n"
                  "ex13_4_needs_rung1 = np.greater(ex13_4_example1, 0.05)\n"],
        "wrong": [one_mistake(_S4, ("[max(q[\"c\"], q[\"u\"]) for q in pts_], 0.10)",
                                    "[max(q[\"c\"], q[\"u\"]) for q in pts_], 0.05)")),        # the 5 % crossing
                  one_mistake(_S4, ("estimate(100.0 / mat.c0,", "estimate(100.0,")),          # c_b, not c_b/c0
                  one_mistake(_S4, ("dim=2", "dim=1")),                                        # the 1D families
                  one_mistake(_S4, ("ex13_4_example1 > 0.05", "ex13_4_example1 > 0.10"))]},  # the wrong rule
    "ex-13-5": {
        "right": ["_, r1, _, _ = ladder_runs['example4_symmetric_load']\n"
                  "p4 = load('example4_symmetric_load').problem\n"
                  "from hydrolab.solve.stepping import Operators\n"
                  "sy = assemble_system(p4, capacity='lumped')\n"
                  "cap = Operators(sy).capacity\n"
                  "ex = ExcessContent(dataclasses.replace(p4, model=RUNG1))\n"
                  "def totals(k):\n"
                  "    y = np.concatenate([r1.u[k].ravel(), r1.c[k]])\n"
                  "    lin = (cap @ y).sum()\n"
                  "    return lin + ex(y).sum(), lin\n"
                  "(m0, l0), (m1, l1) = totals(0), totals(-1)\n"
                  "ex13_5_drift = abs(m1 / m0 - 1)\n"
                  "ex13_5_linear_drift = abs(l1 / l0 - 1)\n"],
        "wrong": [one_mistake(_S5, ("ex13_5_drift = ", "ex13_5_linear_drift_ = "),           # the two swapped
                              ("ex13_5_linear_drift = ", "ex13_5_drift = "))
                  + "ex13_5_linear_drift = ex13_5_linear_drift_\n",
                  one_mistake(_S5, ('_, non4_, _, _ = ladder_runs', 'non4_, _, _, _ = ladder_runs')),   # the linear run
                  one_mistake(_S5, ("y_end = np.concatenate([non4_.u[-1].ravel(), non4_.c[-1]])",    # one step only
                                    "y_end = np.concatenate([non4_.u[1].ravel(), non4_.c[1]])"))]},
    "ex-13-6": {
        "right": ["a, b = undrained4['linear'], undrained4['finite-strain']\n"
                  "ex13_6_probe = {}\n"
                  "for k, name in enumerate(a.probe_names):\n"
                  "    ex13_6_probe[name] = np.max(np.abs(b.probe_c[:, k] - a.probe_c[:, k])) / np.max(np.abs(a.probe_c[:, k]))\n"
                  "ex13_6_worst = sorted(ex13_6_probe, key=lambda n: -ex13_6_probe[n])[0]\n"
                  "g = np.sqrt(((b.u - a.u) ** 2).sum(axis=2))\n"
                  "node = int(np.argmax(g.max(axis=0)))\n"
                  "length, height = a.nodes[:, 0].max(), a.nodes[:, 1].max()\n"
                  "x, y = a.nodes[node]\n"
                  "ex13_6_where = [min(x, length - x), abs(y - height / 2)]\n"
                  "ex13_6_when = a.times[int(np.argmax(g[:, node]))]\n"
                  "ex13_6_gap = g.max() / np.sqrt((a.u ** 2).sum(axis=2)).max()\n"],
        "wrong": [one_mistake(_S6, ("- lin6_.probe(p_)).max() / np.abs(lin6_.probe(p_)).max())",   # mol/m³
                                    "- lin6_.probe(p_)).max())")),
                  one_mistake(_S6, ("float(np.abs(fin6_.probe(p_) - lin6_.probe(p_)).max() / np.abs(lin6_.probe(p_)).max())",
                                    "float(abs(fin6_.probe(p_)[-1] - lin6_.probe(p_)[-1]) / abs(lin6_.probe(p_)[-1]))")),  # the end
                  one_mistake(_S6, ("/ np.abs(lin6_.probe(p_)).max())", "/ np.abs(fin6_.probe(p_)).max())")),  # rung 2's
                  one_mistake(_S6, ("gap6_ = np.linalg.norm(fin6_.u - lin6_.u, axis=-1)",           # |u_2| - |u_lin|
                                    "gap6_ = np.abs(np.linalg.norm(fin6_.u, axis=-1) - np.linalg.norm(lin6_.u, axis=-1))")),
                  one_mistake(_S6, ("ex13_6_worst = max(", "ex13_6_worst = min(")),                # the closest
                  one_mistake(_S6, ("ex13_6_where = (x_mid6_ - abs(x6_ - x_mid6_), abs(y6_ - y_mid6_))",
                                    "ex13_6_where = (x6_, y6_)"))]},                              # the coordinates
}

#: Section 5's runs, standing in: Example 4 on rung 1 (and linear) with 4 geometric steps
_LADDER = '''
def on_rung1(name):
    scene = load(name)
    data = copy.deepcopy(scene.data)
    data["time"]["n_steps"] = 4
    short = Scene(copy.deepcopy(data))
    data["model"], data["name"] = RUNG1, name + "_rung1"
    return run(short), run(Scene(data)), 0.0, 0.0


ladder_runs = {"example4_symmetric_load": on_rung1("example4_symmetric_load")}
'''

#: Section 5b's undrained runs of Example 4, standing in: the linear model and rung 2 on 8 geometric steps
_PLATES = '''
from hydrolab.course.finite_plate import scene_on

undrained4 = {m: run(scene_on("example4_symmetric_load", m, "undrained", n_steps=8)) for m in ("linear", "finite-strain")}
'''


def _exercise_cells(stem, sections=None):
    """The set-up and the exercises' own cells (Section 5's runs standing in before 13.5, Section
    5b's before 13.6)."""
    out = []
    for c in variants.cells(stem, sections):
        gid = variants.grade_id(c)
        if gid == "ex-13-5-solution":
            out.append(nbformat.v4.new_code_cell(_LADDER))
        if gid == "ex-13-6-solution":
            out.append(nbformat.v4.new_code_cell(_PLATES))
        if gid.startswith(tuple(f"ex-13-{k}-" for k in (1, 3, 4, 5, 6))):
            out.append(c)
    return out


def _once(f, key):
    """``f`` remembering its results by ``key`` of its arguments (and the objects they came from)."""
    memo = {}

    def g(*args):
        k = key(*args)
        if k not in memo:
            memo[k] = (f(*args), args)
        return memo[k][0]
    return g


_GRADED: dict = {}


def _graded() -> dict:
    if not _GRADED:
        setup = variants.cells(STEM, sections=set())            # the cells before Section 1
        scene, difference = validity.scene, validity.difference
        try:
            # 13.3's runs, each load run once however many variants and checks ask for it
            validity.scene = _once(scene, lambda family, load, material=None: (family, float(load), id(material)))
            validity.difference = _once(difference, lambda problem, grid: (id(problem), tuple(grid)))
            _GRADED.update(grade(STEM, ANSWERS_13, code=setup + _exercise_cells(STEM)))
        finally:
            validity.scene, validity.difference = scene, difference
    return _GRADED


@pytest.mark.parametrize("stem, exercise, kind, j", cases(STEM, ANSWERS_13))
def test_variant_is_graded_fairly(stem, exercise, kind, j):
    assert_fair(_graded()[exercise, kind, j], kind)


def test_every_exercise_has_its_variants():
    nb = nbformat.read(variants.NOTEBOOKS / f"{STEM}.ipynb", as_version=4)
    exercises = {variants.grade_id(c).rsplit("-", 1)[0] for c in nb.cells
                 if variants.grade_id(c).endswith("-solution")}
    assert exercises - {"ex-13-2"} == set(ANSWERS_13)     # 13.2: tests/test_grading_variants.py
    for key, kinds in ANSWERS_13.items():
        assert len(kinds["right"]) >= 1 and len(kinds["wrong"]) >= 2, key

