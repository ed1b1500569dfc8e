"""Fair grading of notebook 07's Exercise 7.3 (D and E calibrated from a noisy swelling curve, with
their standard errors and correlation, and two predicted scalings), answer by answer, with the
machinery of ``test_grading_variants.py``: the notebook's code cells run in this process, in order,
in one namespace; at the answer cell of 7.3 every variant replaces the solution region in a copy of
the namespace and is graded by the instructor's test cell (hidden checks included).  The run stops
after that test cell: nothing later is needed.

Right answers written differently get full marks: ``curve_fit`` on D and E in SI units (its pcov is
σ̂²(JᵀJ)⁻¹ already), a fit in log-parameters with the covariance carried back (and σ̂ over n, not
n − p), and Gauss–Newton by hand with its own finite differences; the predictions given as an int,
a sympy Rational, a Fraction.  Plausible wrong answers lose points, each failed part saying what was
checked: (JᵀJ)⁻¹ without σ̂², the log-parameters' standard errors taken for those of D and E, the
known noise level instead of σ̂, the scalings of the variance for those of the standard error, E held
at Table 1 (a one-parameter fit), and least_squares left at its default tolerances.
"""
import ast
import contextlib
import io
import re
import warnings

import nbformat
import pytest

from test_grading_variants import NOTEBOOKS, _run, _with_region

STEM = "07_example2_constrained_ends"
EXERCISE = "ex-07-3"

pytestmark = pytest.mark.xdist_group(f"notebook-{STEM}")

_SI_FIT = ("from scipy.optimize import least_squares\n"
           "scale = np.array([mat.D, mat.E])\n"
           "fit = least_squares(lambda q: swelling_curve(T_MEAS, *(q * scale)) - u_meas, [0.6, 0.8],\n"
           "                    xtol=1e-12, ftol=1e-12, gtol=1e-12)\n"
           "ex7_3_D, ex7_3_E = fit.x * scale\n"
           "J = fit.jac / scale\n")
_PREDICTED = ("ex7_3_se_factor_noise_x2 = 2.0\n"
              "ex7_3_se_factor_times_x4 = 0.5\n")
_LOG_FIT = ("from scipy.optimize import least_squares\n"
            "fit = least_squares(lambda q: swelling_curve(T_MEAS, *np.exp(q)) - u_meas, np.log([3e-10, 0.8e6]),\n"
            "                    xtol=1e-12, ftol=1e-12, gtol=1e-12)\n"
            "ex7_3_D, ex7_3_E = np.exp(fit.x)\n"
            "ex7_3_sigma = np.sqrt(np.mean(fit.fun**2))\n"
            "C_log = ex7_3_sigma**2 * np.linalg.inv(fit.jac.T @ fit.jac)      # of (log D, log E)\n")

RIGHT = {
    "curve_fit in SI units": (
        "import sympy\n"
        "from scipy.optimize import curve_fit\n"
        "p, pcov = curve_fit(swelling_curve, T_MEAS, u_meas, p0=(3e-10, 0.8e6))   # pcov: σ̂² (JᵀJ)⁻¹\n"
        "ex7_3_D, ex7_3_E = p\n"
        "r = u_meas - swelling_curve(T_MEAS, *p)\n"
        "ex7_3_sigma = np.sqrt(r @ r / (r.size - 2))\n"
        "ex7_3_se_D, ex7_3_se_E = np.sqrt(np.diag(pcov))\n"
        "ex7_3_corr = pcov[0, 1] / np.sqrt(pcov[0, 0] * pcov[1, 1])\n"
        "ex7_3_se_factor_noise_x2 = 2                       # an int\n"
        "ex7_3_se_factor_times_x4 = sympy.Rational(1, 2)\n"),
    "log-parameters carried back, sigma over n": (
        _LOG_FIT
        + "C = C_log * np.outer([ex7_3_D, ex7_3_E], [ex7_3_D, ex7_3_E])   # d θ = θ d(log θ)\n"
        "ex7_3_se_D, ex7_3_se_E = np.sqrt(np.diag(C))\n"
        "ex7_3_corr = C[0, 1] / np.sqrt(C[0, 0] * C[1, 1])\n"
        "from fractions import Fraction\n"
        "ex7_3_se_factor_noise_x2 = np.float64(2.0)\n"
        "ex7_3_se_factor_times_x4 = Fraction(1, 2)\n"),
    "Gauss-Newton by hand": (
        "theta = np.array([0.8 * mat.D, 0.9 * mat.E])\n"
        "def jac(th, h=1e-7):\n"
        "    cols = []\n"
        "    for j in range(2):\n"
        "        d = np.zeros(2)\n"
        "        d[j] = h * th[j]\n"
        "        cols.append((swelling_curve(T_MEAS, *(th + d)) - swelling_curve(T_MEAS, *(th - d))) / (2 * d[j]))\n"
        "    return np.column_stack(cols)\n"
        "for _ in range(30):\n"
        "    J = jac(theta)\n"
        "    # in relative parameters: in m²/s and Pa, lstsq's cut-off drops the E column as negligible\n"
        "    step = np.linalg.lstsq(J * theta, u_meas - swelling_curve(T_MEAS, *theta), rcond=None)[0]\n"
        "    theta = theta * (1 + step)\n"
        "ex7_3_D, ex7_3_E = theta\n"
        "r = u_meas - swelling_curve(T_MEAS, *theta)\n"
        "ex7_3_sigma = np.linalg.norm(r) / np.sqrt(len(r) - 2)\n"
        "Q, R_ = np.linalg.qr(jac(theta) * theta)              # J diag(θ) = QR\n"
        "Rinv = np.linalg.inv(R_) * theta[:, None]\n"
        "C = ex7_3_sigma**2 * Rinv @ Rinv.T                  # (JᵀJ)⁻¹ = diag(θ) R⁻¹ R⁻ᵀ diag(θ)\n"
        "ex7_3_se_D, ex7_3_se_E = np.sqrt(np.diag(C))\n"
        "ex7_3_corr = C[0, 1] / (ex7_3_se_D * ex7_3_se_E)\n"
        + _PREDICTED),
}

WRONG = {
    "(J^T J)^-1 without sigma^2": (
        _SI_FIT
        + "ex7_3_sigma = np.sqrt(fit.fun @ fit.fun / (T_MEAS.size - 2))\n"
        "C = np.linalg.inv(J.T @ J)                           # σ̂² left out\n"
        "ex7_3_se_D, ex7_3_se_E = np.sqrt(np.diag(C))\n"
        "ex7_3_corr = C[0, 1] / np.sqrt(C[0, 0] * C[1, 1])\n"
        + _PREDICTED),
    "log-parameters' errors for those of D and E": (
        _LOG_FIT
        + "ex7_3_se_D, ex7_3_se_E = np.sqrt(np.diag(C_log))     # of log D and log E, not carried back\n"
        "ex7_3_corr = C_log[0, 1] / np.sqrt(C_log[0, 0] * C_log[1, 1])\n"
        + _PREDICTED),
    "the known noise level for sigma-hat": (
        _SI_FIT
        + "ex7_3_sigma = NOISE                                  # the generator's, not the residuals'\n"
        "C = ex7_3_sigma**2 * np.linalg.inv(J.T @ J)\n"
        "ex7_3_se_D, ex7_3_se_E = np.sqrt(np.diag(C))\n"
        "ex7_3_corr = C[0, 1] / np.sqrt(C[0, 0] * C[1, 1])\n"
        + _PREDICTED),
    "the variance's scalings": (
        _SI_FIT
        + "ex7_3_sigma = np.sqrt(fit.fun @ fit.fun / (T_MEAS.size - 2))\n"
        "C = ex7_3_sigma**2 * np.linalg.inv(J.T @ J)\n"
        "ex7_3_se_D, ex7_3_se_E = np.sqrt(np.diag(C))\n"
        "ex7_3_corr = C[0, 1] / np.sqrt(C[0, 0] * C[1, 1])\n"
        "ex7_3_se_factor_noise_x2 = 4.0                       # σ² doubles? the variance's factors\n"
        "ex7_3_se_factor_times_x4 = 0.25\n"),
    "E held at Table 1": (
        "from scipy.optimize import least_squares\n"
        "fit = least_squares(lambda q: swelling_curve(T_MEAS, q[0] * mat.D, mat.E) - u_meas, [0.6],\n"
        "                    xtol=1e-12, ftol=1e-12, gtol=1e-12)\n"
        "ex7_3_D, ex7_3_E = fit.x[0] * mat.D, mat.E            # E taken as known\n"
        "J = fit.jac / mat.D\n"
        "ex7_3_sigma = np.sqrt(fit.fun @ fit.fun / (T_MEAS.size - 1))\n"
        "ex7_3_se_D = ex7_3_sigma / np.sqrt((J.T @ J)[0, 0])\n"
        "ex7_3_se_E, ex7_3_corr = 0.0, 0.0\n"
        + _PREDICTED),
    "least_squares at its default tolerances": (
        "from scipy.optimize import least_squares\n"
        "fit = least_squares(lambda q: swelling_curve(T_MEAS, *np.exp(q)) - u_meas, np.log([3e-10, 0.8e6]))\n"
        "ex7_3_D, ex7_3_E = np.exp(fit.x)\n"
        "ex7_3_sigma = np.sqrt(fit.fun @ fit.fun / (T_MEAS.size - 2))\n"
        "C = ex7_3_sigma**2 * np.linalg.inv(fit.jac.T @ fit.jac) * np.outer(np.exp(fit.x), np.exp(fit.x))\n"
        "ex7_3_se_D, ex7_3_se_E = np.sqrt(np.diag(C))\n"
        "ex7_3_corr = C[0, 1] / np.sqrt(C[0, 0] * C[1, 1])\n"
        + _PREDICTED),
}
ANSWERS = {"right": RIGHT, "wrong": WRONG}
#: the parts each wrong answer must lose (the rest it keeps), as the words of the part's title
LOSES = {"(J^T J)^-1 without sigma^2": ["the uncertainty"],
         "log-parameters' errors for those of D and E": ["the uncertainty"],
         "the known noise level for sigma-hat": ["the uncertainty"],
         "the variance's scalings": ["the predicted factors"],
         "E held at Table 1": ["the estimate", "the uncertainty"],
         "least_squares at its default tolerances": ["the estimate"]}


def _cells():
    return [c for c in nbformat.read(NOTEBOOKS / f"{STEM}.ipynb", as_version=4).cells if c.cell_type == "code"]


def _grade_id(cell) -> str:
    return cell.metadata.get("nbgrader", {}).get("grade_id", "")


def _grade() -> dict:
    """{(kind, name): (score, points, the checks' summary)} for the variants of 7.3."""
    cells = _cells()
    namespace = {"__name__": "__main__", "display": lambda *a, **k: None}
    for k, cell in enumerate(cells):
        if _grade_id(cell) == f"{EXERCISE}-solution":
            test = cells[k + 1]
            assert _grade_id(test) == f"{EXERCISE}-test"
            points = test.metadata["nbgrader"]["points"]
            out = {}
            for kind, variants in ANSWERS.items():
                for name, region in variants.items():
                    trial = dict(namespace)
                    shown = io.StringIO()
                    with contextlib.redirect_stdout(shown):
                        try:
                            _run(_with_region(cell.source, region), trial)
                        except Exception as e:                  # the answer cell itself fails
                            print(f"answer cell: {type(e).__name__}: {e}")
                        score = _run(test.source, trial)
                    out[kind, name] = (score, points, shown.getvalue())
            return out
        with contextlib.redirect_stdout(io.StringIO()), warnings.catch_warnings():
            warnings.simplefilter("ignore")                     # the notebook's own, shown where it runs
            _run(cell.source, namespace)
    raise AssertionError(f"no answer cell {EXERCISE}-solution in {STEM}")


_GRADED: dict = {}


@pytest.fixture
def graded(monkeypatch):
    """The variants graded once per test session."""
    monkeypatch.setenv("HYDROLAB_HEADLESS", "1")
    if not _GRADED:
        _GRADED.update(_grade())
    return _GRADED


def _lines(shown: str, verdict: str) -> list[str]:
    return [line for line in shown.splitlines() if line.strip().startswith(verdict)]


@pytest.mark.parametrize("kind, name", [(kind, name) for kind, v in ANSWERS.items() for name in v],
                         ids=lambda s: re.sub(r"[^A-Za-z0-9]+", "-", s))
def test_a_right_answer_gets_full_marks_and_a_wrong_one_loses_points_saying_why(graded, kind, name):
    score, points, shown = graded[kind, name]
    if kind == "right":
        assert score == points, shown
        assert "failed" not in shown and "answer cell:" not in shown, shown
    else:
        assert score is not None and 0 <= score < points, shown
        failed = _lines(shown, "failed")
        assert failed and all(re.search(r"\): .+", line) for line in failed), shown


@pytest.mark.parametrize("name", sorted(LOSES), ids=lambda s: re.sub(r"[^A-Za-z0-9]+", "-", s))
def test_a_wrong_answer_loses_the_parts_of_its_mistake_and_keeps_the_others(graded, name):
    """Graded by parts: the fit's mistake costs the estimate, the uncertainty's the uncertainty,
    the prediction's the prediction, and nothing else."""
    score, points, shown = graded["wrong", name]
    failed = [re.sub(r"^\s*failed\s+", "", line) for line in _lines(shown, "failed")]
    assert sorted(f for f in failed for lost in LOSES[name] if f.startswith(lost)) == sorted(failed), shown
    assert all(any(f.startswith(lost) for f in failed) for lost in LOSES[name]), shown
    assert len(_lines(shown, "passed")) == 3 - len(LOSES[name]), shown


def test_the_test_cell_checks_by_parts_and_its_points_are_the_cells():
    cells = _cells()
    test = next(c for c in cells if _grade_id(c) == f"{EXERCISE}-test")
    by_parts = {_grade_id(c).rsplit("-", 1)[0] for c in cells
                if c.metadata.get("nbgrader", {}).get("grade") and "Checks(" in c.source}
    assert EXERCISE in by_parts
    parts = [float(p) for p in re.findall(r"checks\.part\(.+?,\s*([0-9.]+)\):", test.source)]
    assert len(parts) == 3 and sum(parts) == test.metadata["nbgrader"]["points"]
    assert len(RIGHT) >= 1 and len(WRONG) >= 2


def test_no_later_cell_reads_a_name_the_answer_cell_binds():
    """The student version's answer cell raises: a cell after it (but its test) that read one of
    its names would fail there."""
    cells = _cells()
    k = next(i for i, c in enumerate(cells) if _grade_id(c) == f"{EXERCISE}-solution")

    def tree(source):
        return ast.parse("".join(l for l in source.splitlines(True) if not l.lstrip().startswith("%")))

    bound = set()
    for node in ast.walk(tree(cells[k].source)):
        if isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
            bound.add(node.id)
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            bound |= {(a.asname or a.name).split(".")[0] for a in node.names}
    assert {"ex7_3_D", "ex7_3_se_D", "least_squares"} <= bound
    for later in cells[k + 2:]:
        t = tree(later.source)
        own = {n.id for n in ast.walk(t) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Store)}
        own |= {(a.asname or a.name).split(".")[0] for n in ast.walk(t)
                if isinstance(n, (ast.Import, ast.ImportFrom)) for a in n.names}
        read = {n.id for n in ast.walk(t) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Load)}
        assert not (read & bound) - own, (later.source[:80], (read & bound) - own)
