"""Fair grading of notebook 05's build-up, Exercise 5.6 (the rollers column assembled and stepped by
hand), answer by answer, with the machinery of ``test_grading_variants.py``: the notebook's cells run
in this process, in order; at the answer cell of 5.6 every variant replaces the solution regions in a
copy of the namespace and is graded by the instructor's test cell (hidden checks included).  The run
stops after that test cell: nothing later is needed.

Right answers written differently get full marks (a COO assembly with hydrolab's quadrature for M, X,
K_c; a run that keeps the Dirichlet rows as identity rows and solves with ``spsolve``).  Plausible
wrong answers lose points, each failed part saying what was checked: the ion balance without its
transposed coupling c0 Mᵀ, Crank–Nicolson weights instead of backward Euler's, the rollers on the
wrong displacement component, X without det J, and B_v in the wrong dof order.  The wrong ones are
the notebook's own solution with one mistake each, so they follow the solution as it changes.

And the grade does not hang on 5.2: with the student's 5.2 kernel wrong, or unanswered (nbgrader's
stub), the 5.6 solution still gets full marks, since its checks pass hydrolab's kernel.
"""
import contextlib
import io
import re
import textwrap
import warnings

import nbformat
import pytest

from test_grading_variants import NOTEBOOKS, _run, _with_region

STEM = "05_fe_2d"
EXERCISE = "ex-05-6"

pytestmark = pytest.mark.xdist_group(f"notebook-{STEM}")


def _cells():
    return [c for c in nbformat.read(NOTEBOOKS / f"{STEM}.ipynb", as_version=4).cells if c.cell_type == "code"]


def _grade_id(cell) -> str:
    return cell.metadata.get("nbgrader", {}).get("grade_id", "")


def _solution_regions(source: str) -> list[str]:
    """The text of each solution region of a cell, dedented (as ``_with_region`` takes it)."""
    lines, out, k = source.splitlines(True), [], 0
    while k < len(lines):
        if lines[k].strip() == "### BEGIN SOLUTION":
            end = next(j for j in range(k, len(lines)) if lines[j].strip() == "### END SOLUTION")
            out.append(textwrap.dedent("".join(lines[k + 1:end])))
            k = end
        k += 1
    return out


_ANSWER = next(c.source for c in _cells() if _grade_id(c) == f"{EXERCISE}-solution")
ASSEMBLE, RUN = _solution_regions(_ANSWER)


def _one_mistake(region: str, *edits) -> str:
    """``region`` with each (old, new) replaced; each old must occur exactly once."""
    for old, new in edits:
        assert region.count(old) == 1, f"the solution no longer holds {old!r}: update this variant"
        region = region.replace(old, new)
    return region


RIGHT_ASSEMBLE = (
    "import scipy.sparse as sps                       # one COO per block: repeated entries are summed\n"
    "n, cells_ = mesh.n_nodes, mesh.cells\n"
    "C = case_for(2, 'strain').factors(material)[0]\n"
    "geo = geometry(Q4, mesh.nodes[cells_])             # hydrolab's quadrature for M, X, K_c\n"
    "Me = kernels.coupling(geo, (1.0, 1.0, 0.0))\n"
    "Xe, Ke = kernels.mass(geo), material.D * kernels.diffusion(geo)\n"
    "Kse = np.array([elastic(mesh.nodes[e], C) for e in cells_])\n"
    "ud = np.stack([2 * cells_, 2 * cells_ + 1], axis=2).reshape(len(cells_), 8)\n"
    "def coo(values, rows, cols, shape):\n"
    "    r = np.repeat(rows[:, :, None], cols.shape[1], axis=2)\n"
    "    c = np.repeat(cols[:, None, :], rows.shape[1], axis=1)\n"
    "    return sps.coo_matrix((values.ravel(), (r.ravel(), c.ravel())), shape=shape).toarray()\n"
    "return {'K_s': coo(Kse, ud, ud, (2 * n, 2 * n)), 'M': coo(Me, ud, cells_, (2 * n, n)),\n"
    "        'X': coo(Xe, cells_, cells_, (n, n)), 'K_c': coo(Ke, cells_, cells_, (n, n))}\n")

RIGHT_RUN = (
    "import scipy.sparse as sps\n"
    "import scipy.sparse.linalg as spla\n"
    "b = mesh.boundaries\n"
    "# the Dirichlet rows replaced by identity rows (no elimination): the same solution\n"
    "values = {**{2 * k: 0.0 for k in np.r_[b['left'], b['right']]}, **{2 * k + 1: 0.0 for k in b['bottom']},\n"
    "          **{2 * n + k: c_b for k in b['top']}}\n"
    "rows = np.array(sorted(values))\n"
    "c = np.zeros(n)\n"
    "c[b['top']] = c_b\n"
    "Kd = K_s.copy()\n"
    "ur = rows[rows < 2 * n]\n"
    "Kd[ur, :] = 0.0\n"
    "Kd[ur, ur] = 1.0\n"
    "f = -material.chi * material.RT * (M @ c)\n"
    "f[ur] = 0.0\n"
    "u = np.linalg.solve(Kd, f)\n"
    "out_u, out_c = [u.reshape(n, 2)], [c]\n"
    "for k in range(1, len(times)):\n"
    "    dt = times[k] - times[k - 1]\n"
    "    A = np.vstack([np.hstack([K_s, material.chi * material.RT * M]),\n"
    "                   np.hstack([material.c0 * M.T, X + dt * K_c])])\n"
    "    rhs = np.r_[np.zeros(2 * n), material.c0 * (M.T @ u) + X @ c]\n"
    "    A[rows, :] = 0.0\n"
    "    A[rows, rows] = 1.0\n"
    "    rhs[rows] = [values[r] for r in rows]\n"
    "    y = spla.spsolve(sps.csc_matrix(A), rhs)\n"
    "    u, c = y[:2 * n], y[2 * n:]\n"
    "    out_u.append(u.reshape(n, 2))\n"
    "    out_c.append(c)\n"
    "return np.stack(out_u), np.stack(out_c)\n")

_STEP_MATRIX = "A = np.block([[K_s, chi_rt * M], [c0 * M.T, X + dt * K_c]])"
_STEP_RHS = "c0 * M.T @ u + X @ c"
WRONG = {
    "no transposed coupling in the ion balance": [ASSEMBLE, _one_mistake(
        RUN, (_STEP_MATRIX, "A = np.block([[K_s, chi_rt * M], [0 * M.T, X + dt * K_c]])"),
        (_STEP_RHS, "X @ c"))],
    "Crank-Nicolson weights": [ASSEMBLE, _one_mistake(
        RUN, (_STEP_MATRIX, _STEP_MATRIX.replace("X + dt * K_c", "X + 0.5 * dt * K_c")),
        (_STEP_RHS, "c0 * M.T @ u + (X - 0.5 * dt * K_c) @ c"))],
    "rollers on the wrong component": [ASSEMBLE, _one_mistake(
        RUN, ('2 * side["left"], 2 * side["right"]', '2 * side["left"] + 1, 2 * side["right"] + 1'),
        ('2 * side["bottom"] + 1', '2 * side["bottom"]'))],
    "X without det J": [_one_mistake(ASSEMBLE, ("Xe += np.outer(N, N) * dV", "Xe += np.outer(N, N)")), RUN],
    "B_v in the wrong dof order": [_one_mistake(
        ASSEMBLE, ("np.outer(dNdx.T.ravel(), N)", "np.outer(dNdx.ravel(), N)")), RUN],
}
ANSWERS = {"right": {"COO assembly, hydrolab's quadrature": [RIGHT_ASSEMBLE, RUN],
                     "identity rows and spsolve": [ASSEMBLE, RIGHT_RUN],
                     "both written differently": [RIGHT_ASSEMBLE, RIGHT_RUN]},
           "wrong": WRONG}

#: the student's own 5.2 kernel, as 5.6's answer cell uses it: wrong (Gauss weights 1/2), and nbgrader's stub
KERNELS_52 = {
    "wrong": "_right_5_2 = ex5_2_q4_elastic\n"
             "def ex5_2_q4_elastic(coords, C):\n"
             "    return 0.5 * _right_5_2(coords, C)           # the 2 x 2 rule's weights taken as 1/2\n",
    "unanswered": "def ex5_2_q4_elastic(coords, C):\n"
                  "    raise NotImplementedError()\n",
}


def _trial(namespace, answer, test, regions, before=""):
    """(score, the checks' summary, the warnings they recorded) of one variant of 5.6."""
    trial = dict(namespace)
    shown = io.StringIO()
    with contextlib.redirect_stdout(shown):
        if before:
            exec(before, trial)
        try:
            _run(_with_region(answer.source, regions), trial)
        except Exception as e:                          # the answer cell itself fails
            print(f"answer cell: {type(e).__name__}: {e}")
        score = _run(test.source, trial)
    return score, shown.getvalue(), trial["checks"].warnings


def _grade() -> dict:
    """{(kind, name): (score, points, summary)} for the variants of 5.6, and under ("own 5.2", kind)
    the solution graded with the student's 5.2 kernel wrong or unanswered."""
    cells = _cells()
    namespace = {"__name__": "__main__", "display": lambda *a, **k: None}
    out = {}
    for k, cell in enumerate(cells):
        if _grade_id(cell) == f"{EXERCISE}-solution":
            test = cells[k + 1]
            assert _grade_id(test) == f"{EXERCISE}-test"
            points = test.metadata["nbgrader"]["points"]
            for kind, variants in ANSWERS.items():
                for name, regions in variants.items():
                    score, shown, _ = _trial(namespace, cell, test, regions)
                    out[kind, name] = (score, points, shown)
            for kind, before in KERNELS_52.items():
                score, shown, _ = _trial(namespace, cell, test, [ASSEMBLE, RUN], before)
                out["own 5.2", kind] = (score, points, shown)
            return out
        with contextlib.redirect_stdout(io.StringIO()), warnings.catch_warnings():
            warnings.simplefilter("ignore")                 # the notebook's own, shown where it runs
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


@pytest.mark.parametrize("kind, name", [(kind, name) for kind, v in ANSWERS.items() for name in v],
                         ids=lambda s: s.replace(" ", "-"))
def test_a_right_answer_gets_full_marks_and_a_wrong_one_loses_points_saying_why(graded, kind, name):
    score, points, shown = graded[kind, name]
    if kind == "right":
        assert score == points, shown
        assert "failed" not in shown, shown
    else:
        assert score is not None and 0 <= score < points, shown
        failed = [line for line in shown.splitlines() if line.strip().startswith("failed")]
        assert failed and all(re.search(r"\): .+", line) for line in failed), shown


@pytest.mark.parametrize("name", [n for n, (a, _) in WRONG.items() if a == ASSEMBLE])
def test_a_wrong_step_fails_the_comparison_with_hydrolab_and_keeps_the_assembly_points(graded, name):
    score, points, shown = graded["wrong", name]
    assert re.search(r"failed  backward Euler on the column against hydrolab", shown), shown
    assert re.search(r"passed  the four blocks of a 16-cell column", shown), shown


@pytest.mark.parametrize("name", [n for n, (_, r) in WRONG.items() if r == RUN])
def test_a_wrong_assembly_loses_the_assembly_parts_only(graded, name):
    """The run is graded on hydrolab's blocks: a wrong assembly costs its own parts, not the run's."""
    score, points, shown = graded["wrong", name]
    failed = [line for line in shown.splitlines() if line.strip().startswith("failed")]
    assert failed and all("blocks" in line for line in failed), shown
    assert score == points - 1.5, shown


@pytest.mark.parametrize("kind", sorted(KERNELS_52))
def test_the_grade_of_5_6_does_not_hang_on_the_answer_of_5_2(graded, kind):
    score, points, shown = graded["own 5.2", kind]
    assert score == points and "failed" not in shown, shown
    if kind == "wrong":                    # the answer cell shows the student what their kernel does
        gaps = [float(g) for g in re.findall(r"vs hydrolab max \|Δu\| / max\|u\| = ([0-9.e+-]+),", shown)]
        assert gaps and min(gaps) > 0.1, shown
    else:
        assert "answer cell: NotImplementedError" in shown, shown


def test_every_exercise_of_05_graded_by_parts_has_a_right_variant_and_two_wrong_ones():
    by_parts = {_grade_id(c).rsplit("-", 1)[0] for c in _cells()
                if c.metadata.get("nbgrader", {}).get("grade") and "Checks(" in c.source}
    assert EXERCISE in by_parts
    assert len(ANSWERS["right"]) >= 1 and len(ANSWERS["wrong"]) >= 2
