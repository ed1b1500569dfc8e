"""Fair grading of notebook 12's predict-then-slide exercises, answer by answer, with the
course's grader of answer variants (``tests/variants.py``, as ``tests/test_grading_variants.py``
grades 00 and 04): each right answer written differently from the solution gets full marks, and
plausible wrong answers lose points, each failed part saying what was checked.  The notebook's
cells run in this process, headless, in order, up to the last exercise graded (the states drawn
for a reader without a kernel skipped: no exercise reads them); at each answer cell every
variant replaces the solution region in a copy of the namespace and is graded by the
instructor's test cell, hidden checks included.

12.1 (where the indicator turns red): right are a linear reading of the map between its points
(not the log-log one of ``estimate``) and the rule applied to the layer's data with a root
finder, with integer keys; wrong are the difference from rung 1 instead of rung 2, a threshold
not moved with c0, and the last grey notch for the first red one.  12.4 (how far behind a time
step leaves the run): right are the closed form written with ``log1p`` and a ratio measured on
a run of one's own; wrong are Crank–Nicolson's factor, D for D/S, and one step too many.
"""
import re

import nbformat
import pytest

import variants

STEM = "12_interactive"
pytestmark = pytest.mark.xdist_group(f"notebook-{STEM}")

_RUNG2 = ('r_star = brentq(lambda r: estimate(r, 0.0, 0.0, dim=1, pair="rung2")[0] - WARN_ABOVE, '
          "1e-3, 3.0)\n")
_RATE = "lam0 = np.pi**2 * Material().effective_diffusivity() / (4 * HALF**2)\n"

ANSWERS_12 = {
    "ex-12-1": {
        "right": ["pts = MAP['swelling']\n"
                  "loads = [p['c_ratio'] for p in pts]\n"
                  "diffs = [max(p['c2'], p['u2']) for p in pts]\n"
                  "r_star = np.interp(WARN_ABOVE, diffs, loads)      # linear between the two bracketing points\n"
                  "ex12_1_c_red = {159.0: 159 * r_star, 300.0: 300 * r_star}\n"
                  "ex12_1_first_red = {159.0: 40, 300.0: 75}         # read off the slider\n",
                  "from hydrolab.io.linearisation import before\n"
                  "from hydrolab.problem import layer\n"
                  "def red_from(c0):\n"
                  "    m = Material(c0=c0)\n"
                  "    return brentq(lambda c: before(layer(m, HALF, 8, c_b=c)).error2 - WARN_ABOVE, 1.0, 100.0)\n"
                  "ex12_1_c_red = {159: red_from(159.0), 300: red_from(300.0)}   # int keys\n"
                  "ex12_1_first_red = {c0: int(-(-c // 5) * 5) for c0, c in ex12_1_c_red.items()}\n"],
        "wrong": ['r_star = brentq(lambda r: estimate(r, 0.0, 0.0, dim=1, pair="rung1")[0] - WARN_ABOVE, '
                  "1e-3, 3.0)   # rung 1\n"
                  "ex12_1_c_red = {c0: r_star * c0 for c0 in (159.0, 300.0)}\n"
                  "ex12_1_first_red = {c0: 5 * np.ceil(c / 5) for c0, c in ex12_1_c_red.items()}\n",
                  _RUNG2
                  + "ex12_1_c_red = {159.0: r_star * 159.0, 300.0: r_star * 159.0}   # c0 left at Table 1's\n"
                  "ex12_1_first_red = {159.0: 40.0, 300.0: 40.0}\n",
                  _RUNG2
                  + "ex12_1_c_red = {c0: r_star * c0 for c0 in (159.0, 300.0)}\n"
                  "ex12_1_first_red = {c0: 5 * np.floor(c / 5) for c0, c in ex12_1_c_red.items()}   # last grey\n"]},
    "ex-12-4": {
        "right": ["S = Material().storage(Material().oedometric)\n"
                  "lam0 = np.pi**2 / 4 * Material().D / (S * HALF**2)\n"
                  "ex12_4_lag = {dt: np.exp(T_LAG * (lam0 - np.log1p(lam0 * dt) / dt)) for dt in (5000.0, 1000.0)}\n",
                  "from hydrolab.problem import layer\n"
                  "from hydrolab.solve import integrate\n"
                  "ex12_4_lag = {}\n"
                  "for dt in (5000, 1000):                                   # measured on a run of one's own\n"
                  "    t = np.arange(0.0, T_LAG + dt / 2, dt)\n"
                  "    *_, (t_last, st) = integrate(layer(Material(), HALF, 8, c_b=C_B), t, capacity='lumped')\n"
                  "    exact = analytic.concentration_load([0.0], [t_last], Material(), HALF, C_B)[0][0, 0]\n"
                  "    ex12_4_lag[float(dt)] = (C_B - st.c[0]) / (C_B - exact)\n"],
        "wrong": [_RATE
                  + "ex12_4_lag = {dt: ((1 - lam0 * dt / 2) / (1 + lam0 * dt / 2)) ** (T_LAG / dt) * np.exp(lam0 * T_LAG)\n"
                  "              for dt in (5000.0, 1000.0)}                  # Crank-Nicolson's factor\n",
                  "lam0 = np.pi**2 * Material().D / (4 * HALF**2)              # D, not D/S\n"
                  "ex12_4_lag = {dt: (1 + lam0 * dt) ** (-T_LAG / dt) * np.exp(lam0 * T_LAG) for dt in (5000.0, 1000.0)}\n",
                  _RATE
                  + "ex12_4_lag = {dt: (1 + lam0 * dt) ** (-T_LAG / dt - 1) * np.exp(lam0 * T_LAG)   # one step too many\n"
                  "              for dt in (5000.0, 1000.0)}\n"]}}


_GRADED: dict = {}


@pytest.fixture
def graded(monkeypatch):
    """The answers of notebook 12 graded once per test session, headless (the slider cells
    call their callback once and open no widget), the states drawn for a reader without a
    kernel left undrawn (no exercise reads them)."""
    from hydrolab.course import widgets
    monkeypatch.setenv("HYDROLAB_HEADLESS", "1")
    monkeypatch.setattr(widgets, "stills", lambda *args, **kwargs: [])
    if not _GRADED:
        _GRADED.update(variants.grade(STEM, ANSWERS_12))
    return _GRADED


@pytest.mark.parametrize("stem, key, kind, j", [
    pytest.param(*case, id=f"{case[1]}-{case[2]}{case[3]}") for case in variants.cases(STEM, ANSWERS_12)])
def test_a_right_answer_gets_full_marks_and_a_wrong_one_loses_points_saying_why(graded, stem, key, kind, j):
    variants.assert_fair(graded[key, kind, j], kind)


def test_every_exercise_of_12_graded_by_parts_has_a_right_variant_and_two_wrong_ones():
    nb = nbformat.read(variants.NOTEBOOKS / f"{STEM}.ipynb", as_version=4)
    by_parts = {c.metadata["nbgrader"]["grade_id"].rsplit("-", 1)[0] for c in nb.cells
                if c.metadata.get("nbgrader", {}).get("grade") and "Checks(" in c.source}
    assert set(ANSWERS_12) <= by_parts            # 12.2 and 12.3: tests/test_grading_variants_12_others.py
    assert all(len(v["right"]) >= 1 and len(v["wrong"]) >= 2 for v in ANSWERS_12.values())


def test_each_wrong_threshold_loses_the_parts_it_gets_wrong_and_keeps_the_others(graded):
    """12.1 part by part: a threshold left at Table 1's c0 loses the c0 = 300 part and the
    notches (half the point); the last grey notch for the first red one loses the notches only."""
    score, _, shown = graded["ex-12-1", "wrong", 1]
    assert score == 0.5 and re.search(r"failed  c_b\* predicted at c0 = 300", shown), shown
    score, _, shown = graded["ex-12-1", "wrong", 2]
    assert score == 0.75 and re.search(r"failed  the first red notches", shown), shown
