"""The course's exercises under nbgrader: generate the student version, autograde it.

The notebooks in ``notebooks/`` are nbgrader *source* notebooks: each exercise is a solution
cell (``### BEGIN SOLUTION`` ... ``### END SOLUTION``) followed by an autograded test cell
(points, optionally ``### BEGIN HIDDEN TESTS``).  A :class:`Course` is an nbgrader course
folder: it generates the student version (solutions replaced by ``raise
NotImplementedError()``, hidden tests removed) and autogrades submissions as nbgrader does,
through nbgrader's own Python API in this process (one import of nbgrader, not one per call).

Two students are graded:

* ``"solution"``, the instructor's notebook.  It can be handed in already executed (the test
  suite hands in the notebook nbval has just run, so the course is executed once): nbgrader
  then grades the outputs it is given (:meth:`Course.autograde` with ``execute=False``, which
  drops nbgrader's ClearOutput and Execute steps and keeps every other one).
* ``"student"``, the generated student version, always executed by nbgrader.

From the command line, for a few notebooks while writing exercises::

    .venv/bin/python tests/grading.py notebooks/04_fe_1d.ipynb
    .venv/bin/python tests/grading.py --student out/student     # what a class receives
"""
from __future__ import annotations

import contextlib
import os
import shutil
import sys
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = ROOT / "notebooks"
ASSIGNMENT = "course"
TIMEOUT = 900                      # s per cell, as a teacher's nbgrader would allow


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


def stray_errors(nb) -> list[str]:
    """Cells that raised an error but belong to no exercise (neither solution nor test)."""
    bad = []
    for c in nb.cells:
        meta = nbgrader_meta(c)
        if c.cell_type != "code" or meta.get("solution") or meta.get("grade"):
            continue
        if any(o.get("output_type") == "error" for o in c.get("outputs", [])):
            bad.append(c.source[:200])
    return bad


@contextlib.contextmanager
def _grading_environment():
    """What nbgrader and its kernels need, for the length of one call: this venv's scripts on
    PATH (nbgrader runs ``alembic`` when it makes a gradebook) and ``HYDROLAB_HEADLESS=1`` (a
    slider cell calls its callback once and opens no widget comm, on which the execution
    client can stall; see hydrolab.course.widgets).  Restored afterwards."""
    saved = {k: os.environ.get(k) for k in ("PATH", "HYDROLAB_HEADLESS")}
    os.environ["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{saved['PATH'] or ''}"
    os.environ["HYDROLAB_HEADLESS"] = "1"
    try:
        with warnings.catch_warnings():
            # nbgrader's own use of SQLAlchemy sessions warns on every autograde; not ours
            from sqlalchemy.exc import SAWarning
            warnings.simplefilter("ignore", SAWarning)
            yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


_EMPTY_GRADEBOOK: list[Path] = []


def _new_gradebook(root: Path) -> None:
    """An empty gradebook in ``root``, copied from one made once per process: nbgrader asks
    the ``alembic`` command for the schema version of every gradebook it makes, a process
    that takes 2-4 s, once per notebook otherwise."""
    import atexit
    import tempfile
    from nbgrader.api import Gradebook
    if not _EMPTY_GRADEBOOK:
        folder = tempfile.mkdtemp(prefix="hydrolab-gradebook-")
        atexit.register(shutil.rmtree, folder, True)
        path = Path(folder) / "gradebook.db"
        with _grading_environment(), Gradebook(f"sqlite:///{path}"):
            pass
        _EMPTY_GRADEBOOK.append(path)
    shutil.copy(_EMPTY_GRADEBOOK[0], root / "gradebook.db")


class Course:
    """An nbgrader course folder ``root`` holding ``notebooks`` (paths) as one assignment."""

    def __init__(self, root, notebooks):
        self.root = Path(root)
        self.notebooks = [Path(p) for p in notebooks]
        self.source = self.root / "source" / ASSIGNMENT
        self.release = self.root / "release" / ASSIGNMENT

    def _api(self, execute: bool = True):
        from nbconvert.preprocessors import ClearMetadataPreprocessor
        from nbgrader import preprocessors as pp
        from nbgrader.apps import NbGraderAPI
        from traitlets.config import Config
        c = Config()
        c.CourseDirectory.root = str(self.root)
        c.ExecutePreprocessor.timeout = TIMEOUT
        if not execute:               # grade the outputs handed in: nbgrader's steps less two
            c.Autograde.sanitize_preprocessors = [
                pp.DeduplicateIds, pp.OverwriteKernelspec, pp.OverwriteCells, pp.CheckCellMetadata]
            c.Autograde.autograde_preprocessors = [
                pp.IgnorePattern, ClearMetadataPreprocessor, pp.LimitOutput, pp.SaveAutoGrades,
                pp.AssignLatePenalties, pp.CheckCellMetadata]
        return NbGraderAPI(config=c)

    @staticmethod
    def _check(result: dict, what: str) -> None:
        if not result["success"]:
            raise RuntimeError(f"nbgrader {what} failed:\n{result.get('error', '')[-3000:]}\n"
                               f"{result.get('log', '')[-3000:]}")

    def generate(self) -> Path:
        """The student version (``root/release/course``), generated once."""
        if not self.release.exists():
            self.source.mkdir(parents=True)
            for nb in self.notebooks:
                shutil.copy(nb, self.source)
            _new_gradebook(self.root)
            with _grading_environment():
                self._check(self._api().generate_assignment(ASSIGNMENT, force=True),
                            "generate_assignment")
        return self.release

    def autograde(self, student: str, handed_in: dict | None = None,
                  execute: bool = True) -> Report:
        """Autograde ``student``: ``"solution"`` hands in the source notebooks, ``"student"``
        the student version; ``handed_in`` {name: NotebookNode} replaces some of them (an
        executed notebook, a changed answer).  ``execute=False`` grades the outputs as handed
        in.  Returns the student's Report."""
        self.generate()
        origin = self.source if student == "solution" else self.release
        folder = self.root / "submitted" / student / ASSIGNMENT
        if folder.exists():
            shutil.rmtree(folder)
        shutil.copytree(origin, folder)
        for name, nb in (handed_in or {}).items():
            nbformat.write(nb, folder / f"{name}.ipynb")
        with _grading_environment():
            self._check(self._api(execute).autograde(ASSIGNMENT, student, force=True,
                                                     create=True), f"autograde {student}")
        return self.report(student)

    def report(self, student: str) -> Report:
        from nbgrader.api import Gradebook
        out = Report()
        with _grading_environment(), Gradebook(f"sqlite:///{self.root / 'gradebook.db'}") as gb:
            for nb in gb.find_submission(ASSIGNMENT, student).notebooks:
                out.grades[nb.name] = {g.name: (g.score, g.max_score) for g in nb.grades}
                done = self.root / "autograded" / student / ASSIGNMENT / f"{nb.name}.ipynb"
                out.stray_errors[nb.name] = stray_errors(nbformat.read(done, as_version=4))
        return out


def main(argv) -> int:
    import tempfile
    if argv[:1] == ["--student"]:                    # the student version only, for a class
        out = Path(argv[1]).resolve()
        if out.exists():
            shutil.rmtree(out)
        release = Course(out, sorted(NOTEBOOKS.glob("*.ipynb"))).generate()
        print(f"student notebooks in {release}")
        return 0
    paths = [Path(a) for a in argv] or sorted(NOTEBOOKS.glob("*.ipynb"))
    with tempfile.TemporaryDirectory() as tmp:
        course = Course(Path(tmp) / "nbgrader", paths)
        reports = {s: course.autograde(s) for s in ("solution", "student")}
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
