"""The course's exercises under nbgrader: generate the student version, autograde both.

The notebooks in ``notebooks/`` are nbgrader *source* notebooks: each exercise is a solution
cell (``### BEGIN SOLUTION`` ... ``### END SOLUTION``) followed by an autograded test cell
(points, optionally ``### BEGIN HIDDEN TESTS``).  :func:`grade` builds an nbgrader course
folder, generates the student version (solutions replaced by ``raise NotImplementedError()``,
hidden tests removed), submits both the solution and the student version as two students and
autogrades them.  Run from the command line for a few notebooks while writing exercises::

    .venv/bin/python tests/grading.py notebooks/04_fe_1d.ipynb
    .venv/bin/python tests/grading.py --student out/student     # what a class receives
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = ROOT / "notebooks"
ASSIGNMENT = "course"


def nbgrader_meta(cell) -> dict:
    return cell.get("metadata", {}).get("nbgrader", {})


def exercises(path) -> list[str]:
    """grade_ids of the autograded test cells of a notebook (one per exercise)."""
    nb = nbformat.read(path, as_version=4)
    return [nbgrader_meta(c)["grade_id"] for c in nb.cells
            if c.cell_type == "code" and nbgrader_meta(c).get("grade")]


@dataclass
class Report:
    """What autograding found for one student: {notebook: {grade_id: (score, max)}} and the
    errors raised by cells that are not part of an exercise {notebook: [cell source head]}."""
    grades: dict = field(default_factory=dict)
    stray_errors: dict = field(default_factory=dict)

    def score(self) -> tuple[float, float]:
        pairs = [p for nb in self.grades.values() for p in nb.values()]
        return sum(s for s, _ in pairs), sum(m for _, m in pairs)


def _nbgrader(root: Path, *args: str) -> None:
    # headless: the sliders call their callback once and open no widget comm (the execution
    # client can stall on widget cells; see hydrolab.course.widgets)
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}",
               HYDROLAB_HEADLESS="1")
    cmd = [sys.executable, "-m", "nbgrader", *args, f"--CourseDirectory.root={root}",
           "--ExecutePreprocessor.timeout=900", "--log-level=WARN"]
    r = subprocess.run(cmd, cwd=root, env=env, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"nbgrader {' '.join(args)} failed:\n{r.stdout[-3000:]}\n"
                           f"{r.stderr[-3000:]}")


def _stray_errors(path: Path) -> list[str]:
    """Cells that raised an error but belong to no exercise (neither solution nor test)."""
    nb = nbformat.read(path, as_version=4)
    bad = []
    for c in nb.cells:
        meta = nbgrader_meta(c)
        if c.cell_type != "code" or meta.get("solution") or meta.get("grade"):
            continue
        if any(o.get("output_type") == "error" for o in c.get("outputs", [])):
            bad.append(c.source[:200])
    return bad


def student_version(folder, notebooks) -> Path:
    """Generate the student version of ``notebooks`` in the nbgrader course ``folder``; returns
    the folder of the student notebooks (``folder/release/course``)."""
    root = Path(folder)
    source = root / "source" / ASSIGNMENT
    source.mkdir(parents=True)
    for nb in notebooks:
        shutil.copy(nb, source)
    _nbgrader(root, "generate_assignment", ASSIGNMENT, "--force")
    return root / "release" / ASSIGNMENT


def grade(folder, notebooks) -> dict[str, Report]:
    """Generate the student version of ``notebooks`` in the nbgrader course ``folder`` and
    autograde the solution ("solution") and the student version ("student"); returns
    {student: Report}.  The student version is kept in ``folder/release``."""
    from nbgrader.api import Gradebook
    root = Path(folder)
    release = student_version(root, notebooks)
    source = root / "source" / ASSIGNMENT
    for student, origin in (("solution", source), ("student", release)):
        shutil.copytree(origin, root / "submitted" / student / ASSIGNMENT)
    _nbgrader(root, "autograde", ASSIGNMENT, "--create", "--force")
    reports = {}
    with Gradebook(f"sqlite:///{root / 'gradebook.db'}") as gb:
        for student in ("solution", "student"):
            report = Report()
            for nb in gb.find_submission(ASSIGNMENT, student).notebooks:
                report.grades[nb.name] = {g.name: (g.score, g.max_score) for g in nb.grades}
                done = root / "autograded" / student / ASSIGNMENT / f"{nb.name}.ipynb"
                report.stray_errors[nb.name] = _stray_errors(done)
            reports[student] = report
    return reports


def main(argv) -> int:
    import tempfile
    if argv[:1] == ["--student"]:                    # the student version only, for a class
        out = Path(argv[1]).resolve()
        if out.exists():
            shutil.rmtree(out)
        print(f"student notebooks in {student_version(out, sorted(NOTEBOOKS.glob('*.ipynb')))}")
        return 0
    paths = [Path(a) for a in argv] or sorted(NOTEBOOKS.glob("*.ipynb"))
    with tempfile.TemporaryDirectory() as tmp:
        reports = grade(Path(tmp) / "nbgrader", paths)
    ok = True
    for student, report in reports.items():
        got, most = report.score()
        print(f"{student}: {got:g} of {most:g} points")
        for nb, grades in report.grades.items():
            for gid, (s, m) in grades.items():
                print(f"  {nb} {gid}: {s:g}/{m:g}")
            for src in report.stray_errors[nb]:
                ok = False
                print(f"  {nb}: a cell outside the exercises failed: {src[:80]!r}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
