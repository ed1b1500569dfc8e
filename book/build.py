"""Build the course book: the notebooks (with their stored outputs) and this folder's
``conf.py`` and ``index.md`` are gathered in one source folder and rendered by Sphinx.

    .venv/bin/python book/build.py out/book        # what ``make book`` runs
"""
from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
NOTEBOOKS = HERE.parent / "notebooks"


def build(out) -> Path:
    """Render the book into ``out`` (a folder, replaced); returns ``out/index.html``.
    Raises RuntimeError with Sphinx's messages if the build has warnings or errors."""
    out = Path(out).resolve()
    with tempfile.TemporaryDirectory(prefix="hydrolab-book-") as tmp:
        src = Path(tmp) / "src"
        src.mkdir()
        for f in ("conf.py", "index.md"):
            shutil.copy(HERE / f, src)
        for nb in sorted(NOTEBOOKS.glob("*.ipynb")):
            shutil.copy(nb, src)
        stage = Path(tmp) / "html"
        r = subprocess.run([sys.executable, "-m", "sphinx", "-b", "html", "-q", "-W",
                            "--keep-going", str(src), str(stage)], capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError(f"the book did not build cleanly:\n{r.stderr[-4000:]}")
        if out.exists():
            shutil.rmtree(out)
        shutil.copytree(stage, out)           # the previous book stays until this one is whole
    return out / "index.html"


if __name__ == "__main__":
    print(f"book written: {build(sys.argv[1] if len(sys.argv) > 1 else 'out/book')}")
