"""The course's exercises under nbgrader (see ``tests/grading.py``): the solution version gets
full marks from ``nbgrader autograde``; the generated student version runs through, with errors
only in exercise cells, and every exercise test fails on it (so the tests can fail)."""
import pytest

from grading import NOTEBOOKS, exercises, grade

pytest.importorskip("nbgrader", reason="pip install nbgrader (the grade extra)")
COURSE = sorted(NOTEBOOKS.glob("*.ipynb"))


@pytest.fixture(scope="module")
def course(tmp_path_factory):
    folder = tmp_path_factory.mktemp("nbgrader")
    return folder, grade(folder, COURSE)


@pytest.fixture(scope="module")
def reports(course):
    return course[1]


@pytest.mark.parametrize("notebook", COURSE, ids=lambda p: p.stem)
def test_every_notebook_has_at_least_three_exercises(notebook):
    assert len(exercises(notebook)) >= 3


def test_the_course_has_at_least_45_exercises():
    assert sum(len(exercises(nb)) for nb in COURSE) >= 45


def test_the_solution_version_gets_full_marks(reports):
    r = reports["solution"]
    short = {f"{nb}:{g}": s for nb, gs in r.grades.items() for g, s in gs.items() if s[0] < s[1]}
    assert not short, f"exercise tests that the solution fails: {short}"
    got, most = r.score()
    assert got == most > 0
    assert not any(r.stray_errors.values()), r.stray_errors


def test_the_student_version_runs_and_every_exercise_test_fails(reports):
    r = reports["student"]
    passed = {f"{nb}:{g}" for nb, gs in r.grades.items() for g, (s, _) in gs.items() if s > 0}
    assert not passed, f"exercise tests passed by the unanswered student version: {passed}"
    stray = {nb: errs for nb, errs in r.stray_errors.items() if errs}
    assert not stray, f"cells outside the exercises fail in the student version: {stray}"
    assert set(r.grades) == {p.stem for p in COURSE}


def test_the_student_version_holds_no_solution_and_no_hidden_test(course):
    release = sorted((course[0] / "release" / "course").glob("*.ipynb"))
    assert [p.name for p in release] == [p.name for p in COURSE]
    for nb in release:
        text = nb.read_text()
        assert "BEGIN SOLUTION" not in text and "BEGIN HIDDEN TESTS" not in text, nb.name


def test_the_readme_states_the_exercise_count_and_points():
    import re
    import nbformat
    text = (NOTEBOOKS.parent / "README.md").read_text()
    n, points = map(int, re.search(r"\((\d+) in all, 4 or 5 per notebook, (\d+) points\)", text).groups())
    counts = [len(exercises(nb)) for nb in COURSE]
    total = sum(c.metadata["nbgrader"].get("points", 0) for nb in COURSE
                for c in nbformat.read(nb, as_version=4).cells
                if c.metadata.get("nbgrader", {}).get("grade"))
    assert (n, points) == (sum(counts), total) and set(counts) <= {4, 5}
