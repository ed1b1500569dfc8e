"""Fair grading, answer by answer, where the course grades part by part with
:class:`hydrolab.course.checks.Checks` (notebooks 00 and 04, every exercise; 10.4 and 15.1): each right answer
written differently from the solution gets full marks, and plausible wrong answers lose points,
each failed part saying what was checked.  A notebook's cells run in this process, in order; at
each answer cell every variant replaces the solution regions in a copy of the namespace and is
graded by the instructor's test cell (hidden checks included), before the solution goes on.

Among the wrong answers: 4.2 with M transposed (which passes every visible check), a 4.3 that
scatters with ``A[rows, cols] += ...`` (repeated indices dropped), and a 4.4 that puts θ on the
equilibrium row too, as the paper's (38) does (right for loads held from t = 0, wrong when a
traction jumps); among the right ones a 4.4 that solves with ``spsolve`` on a LIL matrix (a
SparseEfficiencyWarning, which must not cost a point), a 4.1 answered with sympy numbers, and a
10.4 that builds its own ``Symbol("omega")`` (before, a TypeError in the test); a 13.2 (Newton's method for rung 1)
whose tangent lacks the excess content's (it converges, linearly: the order check fails it), and
a 15.1 whose storage takes E for λ + 2μ.  A notebook runs only as far as its last exercise graded here.
"""
import re

import matplotlib
import nbformat
import pytest

from variants import NOTEBOOKS, assert_fair, grade
from variants import run as _run, with_regions as _with_region     # noqa: F401 (05, 07, 14 use them)

matplotlib.use("agg")


ANSWERS_04 = {
    "ex-04-1": {
        "right": ['ex4_1_mass_total = sum(integrals["line3"]["mass"]) / h      # a sympy number\n'
                  "ex4_1_coupling_rows = np.array([-1, 1, 0])\n"],
        "wrong": ["ex4_1_mass_total = 2.0                     # integrated over ξ: no Jacobian\n"
                  "ex4_1_coupling_rows = [-1.0, 1.0, 0.0]\n",
                  "ex4_1_mass_total = 1.0\n"
                  "ex4_1_coupling_rows = [0.0, 0.0, 0.0]      # sums to zero, but row by row wrong\n"]},
    "ex-04-2": {
        "right": ['x_ = sp.Symbol("x_", real=True)                      # integrate in x on [0, h]\n'
                  "N_ = sp.Matrix([1 - x_ / ex4_2_h, x_ / ex4_2_h])\n"
                  "B_ = N_.diff(x_)\n"
                  "I_ = lambda m: m.applyfunc(lambda e: sp.integrate(e, (x_, 0, ex4_2_h)))\n"
                  'ex4_2_Ke = {"X": I_(N_ * N_.T), "M": I_(B_ * N_.T),\n'
                  '            "K_s": ex4_2_modulus * I_(B_ * B_.T), "K_c": ex4_2_D * I_(B_ * B_.T)}\n'],
        "wrong": ["ex4_2_N = sp.Matrix([(1 - ex4_2_xi) / 2, (1 + ex4_2_xi) / 2])\n"
                  "ex4_2_B = ex4_2_N.diff(ex4_2_xi) * 2 / ex4_2_h\n"
                  "ex4_2_int = lambda m: m.applyfunc(lambda e: sp.integrate(e * ex4_2_h / 2, (ex4_2_xi, -1, 1)))\n"
                  'ex4_2_Ke = {"K_s": ex4_2_modulus * ex4_2_int(ex4_2_B * ex4_2_B.T),\n'
                  '            "K_c": ex4_2_D * ex4_2_int(ex4_2_B * ex4_2_B.T),\n'
                  '            "M": ex4_2_int(ex4_2_N * ex4_2_B.T),           # transposed\n'
                  '            "X": ex4_2_int(ex4_2_N * ex4_2_N.T)}\n',
                  "ex4_2_N = sp.Matrix([(1 - ex4_2_xi) / 2, (1 + ex4_2_xi) / 2])\n"
                  "ex4_2_B = ex4_2_N.diff(ex4_2_xi) * 2 / ex4_2_h\n"
                  "ex4_2_int = lambda m: m.applyfunc(lambda e: sp.integrate(e, (ex4_2_xi, -1, 1)))   # no h/2\n"
                  'ex4_2_Ke = {"K_s": ex4_2_modulus * ex4_2_int(ex4_2_B * ex4_2_B.T),\n'
                  '            "K_c": ex4_2_D * ex4_2_int(ex4_2_B * ex4_2_B.T),\n'
                  '            "M": ex4_2_int(ex4_2_B * ex4_2_N.T), "X": ex4_2_int(ex4_2_N * ex4_2_N.T)}\n']},
    "ex-04-3": {
        "right": ["import scipy.sparse as sps                           # COO sums repeated entries\n"
                  "h = length / n_el\n"
                  "e = np.arange(n_el)\n"
                  "out = {}\n"
                  "for name, m in KE_LINE2.items():\n"
                  "    ke = np.array(sp.lambdify((ex4_2_h, ex4_2_modulus, ex4_2_D), m)(h, material.oedometric, material.D), dtype=float)\n"
                  "    pairs = ((0, 0), (0, 1), (1, 0), (1, 1))\n"
                  "    rows = np.concatenate([e + a for a, _ in pairs])\n"
                  "    cols = np.concatenate([e + b for _, b in pairs])\n"
                  "    data = np.concatenate([np.full(n_el, ke[a, b]) for a, b in pairs])\n"
                  "    out[name] = sps.coo_matrix((data, (rows, cols)), shape=(n_el + 1, n_el + 1)).toarray()\n"
                  "return out\n"],
        "wrong": ["h = length / n_el\n"
                  "cells = np.column_stack([np.arange(n_el), np.arange(1, n_el + 1)])\n"
                  "rows, cols = np.repeat(cells, 2, axis=1), np.tile(cells, 2)\n"
                  "out = {}\n"
                  "for name, m in KE_LINE2.items():\n"
                  "    ke = np.array(sp.lambdify((ex4_2_h, ex4_2_modulus, ex4_2_D), m)(h, material.oedometric, material.D), dtype=float).ravel()\n"
                  "    out[name] = np.zeros((n_el + 1, n_el + 1))\n"
                  "    out[name][rows, cols] += np.broadcast_to(ke, (n_el, 4))   # repeated indices dropped\n"
                  "return out\n",
                  "h = length / n_el\n"
                  "cells = np.column_stack([np.arange(n_el), np.arange(1, n_el + 1)])\n"
                  "rows, cols = np.repeat(cells, 2, axis=1), np.tile(cells, 2)\n"
                  "out = {}\n"
                  "for name, m in KE_LINE2.items():\n"
                  "    ke = np.array(sp.lambdify((ex4_2_h, ex4_2_modulus, ex4_2_D), m)(h, material.oedometric, material.D), dtype=float)\n"
                  '    ke = (ke.T if name == "M" else ke).ravel()              # each element\'s M transposed\n'
                  "    out[name] = np.zeros((n_el + 1, n_el + 1))\n"
                  "    np.add.at(out[name], (rows, cols), np.broadcast_to(ke, (n_el, 4)))\n"
                  "return out\n"]},
}

_STEP_START = ("chi_rt, c0 = material.chi * material.RT, material.c0\n"
               "load = traction if callable(traction) else (lambda t: traction)\n"
               "fixed = [0, 2 * n - 1]\n"
               "free = [k for k in range(2 * n) if k not in fixed]\n"
               "c = np.zeros(n)\n"
               "c[-1] = c_b\n"
               "f0 = np.zeros(n)\n"
               "f0[-1] = load(times[0])\n"
               "u = np.zeros(n)\n"
               "u[1:] = np.linalg.solve(K_s[1:, 1:], (f0 - chi_rt * M @ c)[1:])\n"
               "us, cs = [u], [c]\n"
               "for k in range(1, len(times)):\n"
               "    dt = times[k] - times[k - 1]\n"
               "    f1 = np.zeros(n)\n"
               "    f1[-1] = load(times[k])\n")
_STEP_END = ("    y = np.zeros(2 * n)\n"
             "    y[-1] = c_b\n"
             "    rhs = rhs - A @ y\n"
             "    y[free] = np.linalg.solve(A[np.ix_(free, free)], rhs[free])\n"
             "    u, c = y[:n], y[n:]\n"
             "    us.append(u)\n"
             "    cs.append(c)\n"
             "return np.array(us), np.array(cs)\n")
ANSWERS_04["ex-04-4"] = {
    "right": [_STEP_START.replace("chi_rt, c0", "import scipy.sparse as sps\nimport scipy.sparse.linalg as spla\nchi_rt, c0")
              + "    A = sps.lil_matrix(np.block([[K_s, chi_rt * M], [c0 * M.T, X + theta * dt * K_c]]))\n"
              "    rhs = np.concatenate([f1, c0 * M.T @ u + (X - (1 - theta) * dt * K_c) @ c])\n"
              "    y = np.zeros(2 * n)\n"
              "    y[-1] = c_b\n"
              "    rhs = rhs - A @ y\n"
              "    y[free] = spla.spsolve(A[free][:, free], rhs[free])     # LIL: SparseEfficiencyWarning\n"
              "    u, c = y[:n], y[n:]\n"
              "    us.append(u)\n"
              "    cs.append(c)\n"
              "return np.array(us), np.array(cs)\n"],
    "wrong": [_STEP_START
              + "    A = np.block([[theta * K_s, theta * chi_rt * M], [c0 * M.T, X + theta * dt * K_c]])\n"
              "    # θ on the equilibrium row too, as (38): θ R_(n+1) + (1 - θ) R_n = F_(n+1)\n"
              "    rhs = np.concatenate([f1 - (1 - theta) * (K_s @ u + chi_rt * M @ c),\n"
              "                          c0 * M.T @ u + (X - (1 - theta) * dt * K_c) @ c])\n" + _STEP_END,
              _STEP_START
              + "    A = np.block([[K_s, chi_rt * M], [c0 * M.T, X + theta * dt * K_c]])\n"
              "    rhs = np.concatenate([f1, c0 * M.T @ u + (X - theta * dt * K_c) @ c])   # θ for 1 - θ\n"
              + _STEP_END]}
ANSWERS_04["ex-04-5"] = {
    "right": ["ex4_5_first = 0.25 / 0.75\n"
              "ex4_5_ratio = -(1 - 0.75) / 0.75\n"
              "ex4_5_states = list(integrate(traction16, dt5 * np.arange(7), \"paper-corrected\", theta=0.75, jump=\"smeared\"))\n"
              "ex4_5_residual = [(sys16.K_s @ s.u + sys16.coupling * (sys16.M @ s.c) - sys16.loads(t)[0])[-1]\n"
              "                  for t, s in ex4_5_states]\n"],
    "wrong": ["ex4_5_first = 1 / 3\n"
              "ex4_5_ratio = 1 / 3                          # the sign of the factor lost\n"
              "ex4_5_residual = [(sys16.K_s @ s.u + sys16.coupling * (sys16.M @ s.c) - sys16.loads(t)[0])[-1]\n"
              "                  for t, s in integrate(traction16, dt5 * np.arange(7), \"paper-corrected\", theta=0.75, jump=\"smeared\")]\n",
              "ex4_5_first = 1 / 3\n"
              "ex4_5_ratio = -1 / 3\n"
              "ex4_5_residual = [(sys16.K_s @ s.u - sys16.loads(t)[0])[-1]          # the chemical term left out\n"
              "                  for t, s in integrate(traction16, dt5 * np.arange(7), \"paper-corrected\", theta=0.75, jump=\"smeared\")]\n"]}


_OWN_SYMBOL = (
    'om = sym.Symbol("omega")                  # an own symbol (no assumptions); w not used\n'
    'b = sym.symbols("b0:3")\n'
    "eqs = [b[0] - b[1] + b[2],                                   # y = 1, dt = 1, t_(n+1) = 0\n"
    "       b[1] - b[2] * (1 + 1 / om) - 1,                        # y = t\n"
    "       -b[1] + b[2] * (1 + 1 / om) ** 2]                      # y = t^2\n"
    "s_ = sym.linsolve(eqs, b)\n"
    "return tuple(next(iter(s_)))\n")
_CONSTANT = (
    "a0, a1, a2 = ex10_4_coefficients(w)\n"
    "dtn = sym.symbols(\"Delta_t_n\", positive=True)\n"
    "y = lambda t: t**3 / 6\n"
    "residual = a0 * y(0) - a1 * y(-dtn) + a2 * y(-dtn - dtn / w)\n"
    "return sym.simplify(-residual / a0 / dtn**3)\n")
_CONSTANT_OWN = (
    'om = sym.Symbol("omega")\n'
    "a0, a1, a2 = ex10_4_coefficients(om)\n"
    "r = -a1 * (-1) ** 3 / 6 + a2 * (-1 - 1 / om) ** 3 / 6      # y = t^3/6, dt = 1\n"
    "return -r / a0\n")
#: 0.4's measured t99, as the solution finds it (shared by the two wrong answers, whose error is
#: in their formula: this part must keep its points)
_MEASURED_T99 = ("_, u_inf = analytic.concentration_load([length], [1e12], m, length, 20.0)\n"
                 "def gap(t):\n"
                 "    _, u_t = analytic.concentration_load([length], [t], m, length, 20.0)\n"
                 "    return u_t[0, 0] / u_inf[0, 0] - 0.99\n"
                 "scale = length**2 / m.D\n"
                 "return brentq(gap, 1e-3 * scale, 1e2 * scale, xtol=1e-9, rtol=1e-14)\n")

ANSWERS_00 = {
    "ex-00-1": {
        "right": ["ex0_1_c_bar = 600                            # an int is a number too\n"
                  "ex0_1_c_increment = 600 - 159\n"
                  "ex0_1_RT = 8.314 * 298.0\n"
                  "ex0_1_RT_body = 8.314 * 310.15\n"],
        "wrong": ["ex0_1_c_bar = 0.6 * 1e3\n"
                  "ex0_1_c_increment = ex0_1_c_bar - mat.c0\n"
                  "ex0_1_RT = mat.R * mat.T\n"
                  "ex0_1_RT_body = mat.R * 37.0                  # degrees Celsius\n",
                  "ex0_1_c_bar = 0.6 * 1e3\n"
                  "ex0_1_c_increment = ex0_1_c_bar                # the total, not the increment\n"
                  "ex0_1_RT = mat.R * mat.T\n"
                  "ex0_1_RT_body = mat.R * 310.15\n"]},
    "ex-00-2": {
        "right": ["ex0_2_ratio_predicted = 4**2\n"
                  "ex0_2_t_sheet = (2e-3 / 4) ** 2 / mat.D\n"],
        "wrong": ["ex0_2_ratio_predicted = 4.0                   # linear in the length\n"
                  "ex0_2_t_sheet = (0.5e-3) ** 2 / mat.D\n",
                  "ex0_2_ratio_predicted = 16.0\n"
                  "ex0_2_t_sheet = (0.5e-3) ** 2 / mat.effective_diffusivity()   # D/S, not D\n"]},
    "ex-00-3": {
        "right": ["ex0_3_c0_star_kmol = (mat.lam + 2 * mat.mu) / (mat.R * mat.T) * 1e-3\n"
                  "ex0_3_ok = lambda c0: Material(convention='printed', c0=c0 * 1e3)\n"
                  "try:\n"
                  "    ex0_3_ok(0.99 * ex0_3_c0_star_kmol)\n"
                  "    ex0_3_accepted_below = True\n"
                  "except ValueError:\n"
                  "    ex0_3_accepted_below = False\n"
                  "try:\n"
                  "    ex0_3_ok(1.01 * ex0_3_c0_star_kmol).effective_diffusivity()\n"
                  "    ex0_3_refused_above = False\n"
                  "except ValueError:\n"
                  "    ex0_3_refused_above = True\n"],
        "wrong": ["ex0_3_c0_star_kmol = (mat.lam + mat.mu) / mat.RT / 1e3   # the plane-strain modulus\n"
                  "def ex0_3_accepted(c0_kmol):\n"
                  "    try:\n"
                  "        Material(convention='printed', c0=c0_kmol * 1e3).effective_diffusivity()\n"
                  "        return True\n"
                  "    except ValueError:\n"
                  "        return False\n"
                  "ex0_3_accepted_below = ex0_3_accepted(0.99 * ex0_3_c0_star_kmol)\n"
                  "ex0_3_refused_above = not ex0_3_accepted(1.01 * ex0_3_c0_star_kmol)\n",
                  "ex0_3_c0_star_kmol = mat.oedometric / mat.RT               # mol/m³, not kmol/m³\n"
                  "ex0_3_accepted_below = True\n"
                  "ex0_3_refused_above = True\n"]},
    "ex-00-4": {
        "right": [["tau99 = 4 / np.pi**2 * np.log(800 / np.pi**2)          # the time in units of L²/D_eff\n"
                   "return tau99 * length**2 / m.effective_diffusivity()\n",
                   "_, u_inf = analytic.concentration_load([length], [1e12], m, length, 1.0)\n"
                   "f = lambda t: analytic.concentration_load([length], [t], m, length, 1.0)[1][0, 0] / u_inf[0, 0] - 0.99\n"
                   "guess = ex0_4_t99(m, length)\n"
                   "return brentq(f, 0.5 * guess, 2 * guess, xtol=1e-10, rtol=1e-14)\n",
                   "ex0_4_swelling_slower = bool(Material(convention='swelling').storage(mat.oedometric) > 1)\n"]],
        "wrong": [["S = m.storage(m.oedometric)\n"
                   "return 4 * S * length**2 / (np.pi**2 * m.D) * np.log(100)     # the 8/π² dropped\n",
                   _MEASURED_T99,
                   "ex0_4_swelling_slower = True\n"],
                  ["S = m.storage(m.oedometric)\n"
                   "return 4 / S * length**2 / (np.pi**2 * m.D) * np.log(800 / np.pi**2)   # 1/S\n",
                   _MEASURED_T99,
                   "ex0_4_swelling_slower = False\n"]]}}


ANSWERS_15 = {"ex-15-1": {
    "right": ["import sympy\n"
              "E_, nu_ = sympy.symbols('E nu', positive=True)\n"
              "S_ = 1 + mat.RT * mat.c0 * (1 + nu_) * (1 - 2 * nu_) / (E_ * (1 - nu_))   # λ + 2μ by hand\n"
              "ex15_1_D = sympy.Rational(1, 4)\n"
              "ex15_1_E = S_.subs({E_: 2.16e6, nu_: 0.1}) / S_.subs({E_: 0.54e6, nu_: 0.1})\n"
              "ex15_1_balance = sympy.Rational(441 * 275, 11000)\n"],
    "wrong": ["ex15_1_D = 9.8e-10 / 2.45e-10                 # times taken to grow with D\n"
              "ex15_1_E = 0.54e6 / 2.16e6                    # times as 1/E, as a consolidation coefficient\n"
              "ex15_1_balance = 441.0 * 0.275 / 11.0\n",
              "ex15_1_D = 0.25\n"
              "S_ = lambda E: 1 + mat.RT * mat.c0 / E        # E in place of λ + 2μ\n"
              "ex15_1_E = S_(2.16e6) / S_(0.54e6)\n"
              "ex15_1_balance = 441.0 * 0.275 / 22.0         # spread over the whole plate, both halves\n"]}}


_NEWTON_13 = """y = np.array(y, dtype=float)
y[ex13_2_fixed] = ex13_2_g
free = np.setdiff1d(np.arange(y.size), ex13_2_fixed)
A_ = ex13_2_A.toarray()
def tangent_(v):
    J = A_.copy()
    J[ex13_2_n_u:] += ex13_2_n.jacobian(v).toarray(){tangent}
    return J[np.ix_(free, free)]
J_, updates = tangent_(y), []
while len(updates) < max_iter:
    if not chord{refactor}:
        J_ = tangent_(y)
    r = ex13_2_A @ y - ex13_2_b
    r[ex13_2_n_u:] {sign}= ex13_2_n(y)
    delta = np.linalg.solve(J_, -r[free])
    y[free] = y[free] + delta
    updates.append(np.linalg.norm(delta) / np.linalg.norm(y))
    if updates[-1] <= tol:
        break
return y, updates
"""
ANSWERS_13 = {"ex-13-2": {
    "right": [_NEWTON_13.format(tangent="", refactor=" and updates", sign="+")],       # dense, its own loop
    "wrong": [_NEWTON_13.format(tangent=" * 0.0", refactor=" and updates", sign="+"),  # the tangent of A alone
              _NEWTON_13.format(tangent="", refactor=" and updates", sign="-"),        # the excess with its sign flipped
              _NEWTON_13.format(tangent="", refactor="", sign="+").replace("if not chord:", "if True:")]}}  # chord refactors


ANSWERS = {"00_overview": ANSWERS_00, "04_fe_1d": ANSWERS_04, "13_linear_validity": ANSWERS_13,
           "15_parameter_sweeps": ANSWERS_15,
           "10_speed_vs_error": {"ex-10-4": {
               "right": [[_OWN_SYMBOL, _CONSTANT_OWN]],
               "wrong": [["return (sym.Rational(3, 2), sym.Integer(2), sym.Rational(1, 2))   # the constant-step BDF2\n",
                          _CONSTANT],
                         [_OWN_SYMBOL, _CONSTANT.replace("return sym.simplify(-residual", "return sym.simplify(residual")]]}}}


_GRADED: dict = {}


@pytest.fixture
def graded(monkeypatch):
    """The answers of a notebook graded once per test session (``graded(stem)``)."""
    monkeypatch.setenv("HYDROLAB_HEADLESS", "1")

    def get(stem):
        if stem not in _GRADED:
            _GRADED[stem] = grade(stem, ANSWERS[stem])
        return _GRADED[stem]
    return get


CASES = [(stem, key, kind, j) for stem, answers in ANSWERS.items() for key, kinds in answers.items()
         for kind, regions in kinds.items() for j in range(len(regions))]


@pytest.mark.parametrize("stem, key, kind, j", [
    pytest.param(*case, id=f"{case[1]}-{case[2]}{case[3]}",
                 marks=pytest.mark.xdist_group(f"notebook-{case[0]}")) for case in CASES])
def test_a_right_answer_gets_full_marks_and_a_wrong_one_loses_points_saying_why(graded, stem, key, kind, j):
    assert_fair(graded(stem)[key, kind, j], kind)


@pytest.mark.parametrize("stem", ["00_overview", "04_fe_1d"])
def test_every_exercise_of_a_notebook_graded_by_parts_has_a_right_variant_and_two_wrong_ones(stem):
    nb = nbformat.read(NOTEBOOKS / f"{stem}.ipynb", as_version=4)
    ids = {c.metadata["nbgrader"]["grade_id"].rsplit("-", 1)[0] for c in nb.cells
           if c.metadata.get("nbgrader", {}).get("grade")}
    assert set(ANSWERS[stem]) == ids
    assert all(len(v["right"]) >= 1 and len(v["wrong"]) >= 2 for a in ANSWERS.values() for v in a.values())


@pytest.mark.xdist_group("notebook-04_fe_1d")
def test_the_theta_weighted_equilibrium_fails_only_where_a_load_jumps(graded):
    """θ on both rows is right for loads held from t = 0 (the visible checks pass it): only
    the sudden traction finds it, and it loses that part alone."""
    score, points, shown = graded("04_fe_1d")["ex-04-4", "wrong", 0]
    assert score == points - 0.5, shown
    assert re.search(r"failed  a traction applied suddenly", shown), shown


@pytest.mark.xdist_group("notebook-04_fe_1d")
def test_a_warning_from_a_right_answer_costs_nothing(graded):
    """spsolve on a LIL matrix warns (SparseEfficiencyWarning): nbgrader would score a cell
    that prints it on stderr 0; the checks record it and give full marks."""
    g = graded("04_fe_1d")
    assert any("CSC or CSR" in w for w in g["ex-04-4", "right", 0, "warned"])
    score, points, _ = g["ex-04-4", "right", 0]
    assert score == points
