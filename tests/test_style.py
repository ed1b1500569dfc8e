"""One figure style for the course: every notebook applies hydrolab.course.style before its
first figure, none overrides it, and no text is set below the smallest font."""
import json
import re
from pathlib import Path

import pytest

from hydrolab.course import style

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
SMALL = re.compile(r"fontsize\s*=\s*(\d+(?:\.\d+)?)")


def code_cells(path):
    return ["".join(c["source"]) for c in json.loads(path.read_text())["cells"]
            if c["cell_type"] == "code"]


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda p: p.stem)
def test_each_notebook_uses_the_course_style_before_its_first_figure(notebook):
    cells = code_cells(notebook)
    first_style = next(i for i, c in enumerate(cells) if "style.use()" in c)
    figures = [i for i, c in enumerate(cells) if re.search(r"plt\.(subplots|figure)\(|make_figure\(", c)]
    assert not figures or first_style <= figures[0]
    assert not any("rcParams" in c for c in cells)
    sizes = [float(s) for c in cells for s in SMALL.findall(c)]
    assert all(s >= style.SMALLEST_FONT for s in sizes), sizes


def test_the_style_meets_the_smallest_font_and_resolution():
    s = style.STYLE
    assert s["figure.dpi"] >= 100 and s["savefig.dpi"] >= 100
    assert min(v for k, v in s.items() if k.endswith(("size", "fontsize"))) >= style.SMALLEST_FONT


def test_course_modules_set_no_smaller_font():
    for module in (ROOT / "hydrolab" / "course").glob("*.py"):
        sizes = [float(s) for s in SMALL.findall(module.read_text())]
        assert all(s >= style.SMALLEST_FONT for s in sizes), (module.name, sizes)
