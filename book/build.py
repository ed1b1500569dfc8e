"""Build the course book, in one of two editions: the notebooks (with their stored outputs),
the reference pages of ``docs/`` and this folder's ``conf.py`` and ``index.md`` are gathered in
one source folder and rendered by Sphinx.

* ``student`` (what ``make book`` builds): each notebook as nbgrader releases it to a class,
  every solution replaced by its stub, every hidden test and mark scheme removed, the outputs
  of the exercises' cells cleared, and cells tagged ``instructor`` dropped; a page's download
  button gives that student notebook.  No launch button: Binder would open the repository,
  which holds the instructor's notebooks.
* ``instructor`` (``make book-instructor``): the notebooks as they are, answers and hidden
  tests included, with Binder launch buttons on the repository's branch.

    .venv/bin/python book/build.py out/book                      # the student edition
    .venv/bin/python book/build.py out/book-instructor instructor
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import nbformat

HERE = Path(__file__).resolve().parent
NOTEBOOKS = HERE.parent / "notebooks"
#: the reference pages (Markdown), the same in both editions
DOCS = HERE.parent / "docs"
EDITIONS = ("student", "instructor")
#: the tag of a cell meant for the teacher alone (dropped from the student edition)
INSTRUCTOR_TAG = "instructor"


def _grading(cell) -> dict:
    return cell.get("metadata", {}).get("nbgrader", {})


def student_version(path) -> nbformat.NotebookNode:
    """The notebook at ``path`` as a class receives it: nbgrader's own preprocessors replace
    each solution by its stub and remove the hidden tests and mark schemes; the outputs of
    solution and test cells (made by the answers) are cleared; ``instructor`` cells go."""
    from nbgrader.preprocessors import ClearHiddenTests, ClearMarkScheme, ClearSolutions
    nb = nbformat.read(path, as_version=4)
    resources: dict = {}
    for step in (ClearSolutions, ClearHiddenTests, ClearMarkScheme):
        nb, resources = step().preprocess(nb, resources)
    nb.cells = [c for c in nb.cells if INSTRUCTOR_TAG not in c.get("metadata", {}).get("tags", [])]
    for c in nb.cells:
        meta = _grading(c)
        if c.cell_type == "code" and (meta.get("solution") or meta.get("grade")):
            c.outputs, c.execution_count = [], None
    return nb


def build(out, edition: str = "student") -> Path:
    """Render the ``edition`` of the book into ``out`` (a folder, replaced); returns
    ``out/index.html``.  Raises RuntimeError with Sphinx's messages if the build has warnings
    or errors."""
    if edition not in EDITIONS:
        raise ValueError(f"edition = {edition!r} is out of range: allowed one of {EDITIONS}")
    out = Path(out).resolve()
    with tempfile.TemporaryDirectory(prefix="hydrolab-book-") as tmp:
        src = Path(tmp) / "src"
        src.mkdir()
        for f in ("conf.py", "index.md"):
            shutil.copy(HERE / f, src)
        shutil.copytree(DOCS, src / "docs")
        for nb in sorted(NOTEBOOKS.glob("*.ipynb")):
            if edition == "student":
                nbformat.write(student_version(nb), src / nb.name)
            else:
                shutil.copy(nb, src)
        stage = Path(tmp) / "html"
        r = subprocess.run([sys.executable, "-m", "sphinx", "-b", "html", "-q", "-W",
                            "--keep-going", "-t", edition, str(src), str(stage)],
                           capture_output=True, text=True,
                           env={**os.environ, "HYDROLAB_BOOK_EDITION": edition})
        if r.returncode != 0:
            raise RuntimeError(f"the book did not build cleanly:\n{r.stderr[-4000:]}")
        _publish(stage, out)
    return out / "index.html"


def _publish(stage: Path, out: Path) -> None:
    """Replace the folder ``out`` by ``stage`` as a whole: the new book is copied beside it
    under a hidden name, then renamed into place (the previous book renamed aside first and
    removed after), so an interrupt leaves the previous book or the new one, never half of
    one (at worst, between the two renames, the previous one under its hidden name).  A
    symlink at ``out`` is refused, not followed."""
    if out.is_symlink():
        raise ValueError(f"out = {str(out)!r} is a symbolic link: allowed a folder or a new path")
    out.parent.mkdir(parents=True, exist_ok=True)
    new = Path(tempfile.mkdtemp(prefix=f".{out.name}-new-", dir=out.parent))
    try:
        shutil.copytree(stage, new, dirs_exist_ok=True)
    except BaseException:                 # a full disk, an interrupt: no half book left behind
        shutil.rmtree(new, ignore_errors=True)
        raise
    old = out.parent / f".{out.name}-old-{new.name.rsplit('-', 1)[1]}"
    if out.exists():
        os.replace(out, old)
    os.replace(new, out)
    if old.exists():
        shutil.rmtree(old)


if __name__ == "__main__":
    where = sys.argv[1] if len(sys.argv) > 1 else "out/book"
    print(f"book written: {build(where, *sys.argv[2:3])}")
