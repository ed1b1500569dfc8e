"""The course's exercises under nbgrader (see ``tests/grading.py``), one notebook at a time:
the solution version gets full marks from ``nbgrader autograde``; the generated student
version runs through, with errors only in exercise cells, and every exercise test fails on it
(so the tests can fail).

The solution version graded is the notebook nbval has just executed in this run (the root
``conftest.py`` keeps its outputs and runs these tests after its cells, on the same worker);
where nbval has not run it (this file alone, say), nbgrader executes it.

Executing the student version costs as much as executing the course again (about 320 s of
the workers' time on 2 cores), so ``make test`` executes it for ``EXECUTED`` only and reads
every notebook's student version for the same two faults (``tests/unanswered.py``: a cell
outside the exercises that needs an answer, a test that needs none of its own); ``make
course`` executes every student version (``HYDROLAB_STUDENT_RUNS=all``).
"""
import os
import re

import nbformat
import pytest

from grading import NOTEBOOKS, Course, exercises
from unanswered import unanswered

pytest.importorskip("nbgrader", reason="pip install nbgrader (the grade extra)")
COURSE = sorted(NOTEBOOKS.glob("*.ipynb"))
# executed in make test: the overview and the sliders (short, every exercise kind but code)
# and the 1D method from scratch (code answers: functions, an assembly, a θ-step)
EXECUTED = [p for p in COURSE if os.environ.get("HYDROLAB_STUDENT_RUNS") == "all"
            or p.stem in ("00_overview", "12_interactive", "04_fe_1d")]


def per_notebook(paths):
    """One parameter per notebook, in the notebook's xdist group (see the root conftest)."""
    return [pytest.param(p, id=p.stem, marks=pytest.mark.xdist_group(f"notebook-{p.stem}"))
            for p in paths]


@pytest.fixture(scope="module")
def courses(tmp_path_factory):
    """{notebook stem: its own nbgrader Course}, made on first use."""
    made = {}

    def get(path):
        if path.stem not in made:
            made[path.stem] = Course(tmp_path_factory.mktemp(f"nbgrader-{path.stem}"), [path])
        return made[path.stem]
    return get


@pytest.mark.parametrize("notebook", COURSE, ids=lambda p: p.stem)
def test_every_notebook_has_at_least_three_exercises(notebook):
    assert len(exercises(notebook)) >= 3


@pytest.mark.parametrize("notebook", COURSE, ids=lambda p: p.stem)
def test_every_exercise_is_stated_before_its_answer_cell(notebook):
    """The markdown cell just before each answer cell states the exercise (its heading names
    it), asks for a prediction first and says how it will be checked; the test cell holds
    checks, not the statement (a student reads the cells in order)."""
    cells = nbformat.read(notebook, as_version=4).cells
    for k, cell in enumerate(cells):
        meta = cell.metadata.get("nbgrader", {})
        if cell.cell_type != "code" or not (meta.get("solution") or meta.get("grade")):
            continue
        number = "{}.{}".format(*map(int, re.match(r"ex-(\d+)-(\d+)-", meta["grade_id"]).groups()))
        if meta.get("grade"):
            assert not cell.source.lstrip().startswith("# Exercise"), meta["grade_id"]
            continue
        before = cells[k - 1]
        said = before.source.lower()
        assert before.cell_type == "markdown", meta["grade_id"]
        assert re.search(rf"^### Exercise {re.escape(number)}\b", before.source, re.M), meta["grade_id"]
        assert re.search(r"predict|before you run|before running|guess|by hand first", said), meta["grade_id"]
        assert re.search(r"how it is checked|the test|tests? (compare|check|ask)|checks?\b", said), \
            meta["grade_id"]


def test_the_course_has_at_least_45_exercises():
    assert sum(len(exercises(nb)) for nb in COURSE) >= 45


@pytest.mark.parametrize("notebook", per_notebook(COURSE))
def test_the_solution_version_gets_full_marks(courses, executed_notebook, notebook):
    executed = executed_notebook(notebook)
    handed_in = None if executed is None else {notebook.stem: executed}
    r = courses(notebook).autograde("solution", handed_in, execute=executed is None)
    grades = r.grades[notebook.stem]
    assert set(grades) == set(exercises(notebook))
    short = {g: s for g, s in grades.items() if s[0] < s[1]}
    assert not short, f"exercise tests that the solution fails: {short}"
    got, most = r.score()
    assert got == most > 0
    assert not r.stray_errors[notebook.stem], r.stray_errors


@pytest.mark.parametrize("notebook", per_notebook(EXECUTED))
def test_the_student_version_runs_and_every_exercise_test_fails(courses, notebook):
    r = courses(notebook).autograde("student")
    grades = r.grades[notebook.stem]
    assert set(grades) == set(exercises(notebook))
    passed = {g for g, (s, _) in grades.items() if s > 0}
    assert not passed, f"exercise tests passed by the unanswered student version: {passed}"
    assert not r.stray_errors[notebook.stem], \
        f"cells outside the exercises fail in the student version: {r.stray_errors}"


@pytest.mark.parametrize("notebook", per_notebook(COURSE))
def test_the_student_version_holds_no_solution_and_no_hidden_test(courses, notebook):
    release = sorted(courses(notebook).generate().glob("*.ipynb"))
    assert [p.name for p in release] == [notebook.name]
    text = release[0].read_text()
    assert "BEGIN SOLUTION" not in text and "BEGIN HIDDEN TESTS" not in text


def _release(courses, notebook):
    return nbformat.read(courses(notebook).generate() / notebook.name, as_version=4)


@pytest.mark.parametrize("notebook", per_notebook(COURSE))
def test_the_student_version_needs_no_answer_outside_the_exercises_and_every_test_needs_its_own(
        courses, notebook):
    faults = unanswered(nbformat.read(notebook, as_version=4), _release(courses, notebook))
    assert not faults["stray"], f"cells outside the exercises that need an answer: {faults['stray']}"
    assert not faults["can pass"], \
        f"exercise tests that read nothing their own answer cell leaves unbound: {faults['can pass']}"


def _cell(nb, grade_id: str):
    return next(c for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade_id") == grade_id)


def _read_release(tmp_path, nb, name: str) -> dict:
    """unanswered() of ``nb`` against nbgrader's own release of it."""
    path = tmp_path / "changed" / name
    path.parent.mkdir(exist_ok=True)
    nbformat.write(nb, path)
    release = Course(tmp_path / f"nbgrader-{path.stem}", [path]).generate()
    return unanswered(nb, nbformat.read(release / name, as_version=4))


def test_reading_the_student_version_finds_both_faults(tmp_path):
    """The reading can fail, on nbgrader's own release of 04 and 00 changed so that the
    executed student version would show each fault: a cell outside the exercises that calls
    4.3's assembly (a stub there), one that reads a list 0.1's answer appends to, and 4.3's
    visible test replaced by one that reads none of 4.3's names (its checks made hidden)."""
    nb = nbformat.read(NOTEBOOKS / "04_fe_1d.ipynb", as_version=4)
    test = _cell(nb, "ex-04-3-test")
    nb.cells.insert(nb.cells.index(test) + 1,
                    nbformat.v4.new_code_cell("blocks_again = ex4_3_assemble(3, L, mat)"))
    test.source = "assert L > 0\n### BEGIN HIDDEN TESTS\n" + test.source.replace(
        "### BEGIN HIDDEN TESTS\n", "").replace("### END HIDDEN TESTS", "") + "\n### END HIDDEN TESTS\n"
    faults = _read_release(tmp_path, nb, "04_fe_1d.ipynb")
    assert faults["can pass"] == ["ex-04-3-test"], faults
    assert [f for f in faults["stray"] if "reads ex4_3_assemble" in f], faults

    nb = nbformat.read(NOTEBOOKS / "00_overview.ipynb", as_version=4)
    answer = _cell(nb, "ex-00-1-solution")
    answer.source = "ex0_1_log = []\n" + answer.source.replace(
        "### BEGIN SOLUTION\n", "### BEGIN SOLUTION\nex0_1_log.append('converted')\n")
    nb.cells.insert(nb.cells.index(answer) + 2, nbformat.v4.new_code_cell("print(ex0_1_log[0])"))
    faults = _read_release(tmp_path, nb, "00_overview.ipynb")
    assert faults == {"stray": [faults["stray"][0]], "can pass": []} and "reads ex0_1_log" in faults["stray"][0], faults


def test_a_wrong_answer_loses_its_points_whether_nbgrader_executes_it_or_not(tmp_path):
    """The grading can fail, part by part: 00.1 answered with c in kmol/m³ instead of mol/m³
    loses the two parts that read it (c̄ and the increment) and keeps the two RT parts, 0.5 of
    its point (nbgrader's partial credit from the cell's numeric output), both when nbgrader
    executes the notebook and when it grades the executed notebook handed in (as the suite
    hands in nbval's run), and the other exercises keep theirs."""
    path = NOTEBOOKS / "00_overview.ipynb"
    nb = nbformat.read(path, as_version=4)
    answer = next(c for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade_id") == "ex-00-1-solution")
    assert "ex0_1_c_bar = 0.6 * 1e3" in answer.source
    answer.source = answer.source.replace("ex0_1_c_bar = 0.6 * 1e3", "ex0_1_c_bar = 0.6")
    course = Course(tmp_path / "nbgrader", [path])
    executed = course.autograde("solution", {path.stem: nb})
    done = nbformat.read(course.root / "autograded" / "solution" / "course" / path.name, as_version=4)
    graded = course.autograde("solution", {path.stem: done}, execute=False)
    for r in (executed, graded):
        grades = r.grades[path.stem]
        assert grades["ex-00-1-test"] == (0.5, 1.0)
        assert all(s == m > 0 for g, (s, m) in grades.items() if g != "ex-00-1-test")


def test_the_readme_and_the_course_page_state_the_exercise_count_and_points():
    text = (NOTEBOOKS.parent / "README.md").read_text() + (NOTEBOOKS.parent / "docs" / "course.md").read_text()
    stated = re.findall(r"\((\d+) in all, 4 to 6 per notebook, (\d+) points\)", " ".join(text.split()))
    assert len(stated) == 2, stated
    (n, points), = {tuple(map(int, s)) for s in stated}
    counts = [len(exercises(nb)) for nb in COURSE]
    total = sum(c.metadata["nbgrader"].get("points", 0) for nb in COURSE
                for c in nbformat.read(nb, as_version=4).cells
                if c.metadata.get("nbgrader", {}).get("grade"))
    assert (n, points) == (sum(counts), total) and set(counts) <= {4, 5, 6}


@pytest.mark.parametrize("notebook", COURSE, ids=lambda p: p.stem)
def test_every_notebook_ends_with_what_was_learned_and_where_to_go_next(notebook):
    """No section after the Checks, and the closing cell says what the student learned and
    links to a notebook of the course that comes next (no dead end)."""
    cells = nbformat.read(notebook, as_version=4).cells
    marks = [c for c in cells if c.cell_type == "markdown"]
    at = [k for k, c in enumerate(cells) if c.cell_type == "markdown" and re.search(r"^## Checks", c.source, re.M)]
    assert len(at) == 1, notebook.stem
    later = [c.source.splitlines()[0] for c in cells[at[0] + 1:] if c.cell_type == "markdown"
             and re.search(r"^## ", c.source, re.M)]
    assert later == [], later
    closing = next(c.source for c in reversed(marks) if "What you learned" in c.source)
    nxt = re.search(r"What comes next\**:?(.*)", closing, re.S)
    assert nxt, notebook.stem
    links = re.findall(r"\]\(([^)]+\.ipynb)\)", nxt.group(1))
    names = {p.name for p in COURSE}
    assert links and set(links) <= names, (notebook.stem, links)


def _by_parts(text: str) -> set[str]:
    """The exercises the course page says are graded part by part: every exercise of the
    notebooks it names ("00–04, 06"), and the single exercises it names ("5.6, 7.3")."""
    said = re.search(r"The test cells of notebooks (.*?)(?: \(every exercise\))?(?:, and of exercises (.*?))?,? "
                     r"grade each part", " ".join(text.split()))
    notebooks, singles = said[1], said[2] or ""
    stems = set()
    for item in re.split(r",\s*|\s+and\s+", notebooks):
        a, _, b = item.partition("–")
        stems |= {f"{k:02d}" for k in range(int(a), int(b or a) + 1)}
    found = {f"{int(nb.stem[:2])}.{k}" for nb in COURSE if nb.stem[:2] in stems
             for k in range(1, len(exercises(nb)) + 1)}
    return found | set(filter(None, re.split(r",\s*|\s+and\s+", singles)))


def test_the_course_page_names_the_exercises_graded_by_parts():
    """Exactly the exercises whose test cells grade with Checks, as the course page says."""
    graded = set()
    for nb in COURSE:
        for cell in nbformat.read(nb, as_version=4).cells:
            meta = cell.metadata.get("nbgrader", {})
            if meta.get("grade") and "Checks(" in cell.source:
                n, k = re.match(r"ex-(\d+)-(\d+)-test", meta["grade_id"]).groups()
                graded.add(f"{int(n)}.{int(k)}")
    assert graded == _by_parts((NOTEBOOKS.parent / "docs" / "course.md").read_text())
