"""One figure style for the course: every notebook applies hydrolab.course.style before its
first figure, none overrides it, no text is set below the smallest font, and no figure is so wide
that the book shrinks its text below that font (stored outputs and the sizes the code asks for)."""
import base64
import json
import re
import struct
from pathlib import Path

import pytest

from hydrolab.course import style

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
SMALL = re.compile(r"fontsize\s*=\s*(\d+(?:\.\d+)?)")
FIGSIZE = re.compile(r"figsize\s*=\s*\(\s*(\d+(?:\.\d+)?)\s*,")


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


def _pngs(path):
    """(cell index, width px, dpi) of every PNG a notebook stores."""
    for i, cell in enumerate(json.loads(path.read_text())["cells"]):
        for out in cell.get("outputs", []):
            png = out.get("data", {}).get("image/png")
            if png:
                raw = base64.b64decode(png)
                width = struct.unpack(">I", raw[16:20])[0]
                at = raw.find(b"pHYs")                       # pixels per metre, unit 1 = metre
                per_metre, _, unit = struct.unpack(">IIB", raw[at + 4:at + 13])
                yield i, width, per_metre * 0.0254 if at > 0 and unit == 1 else None


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda p: p.stem)
def test_every_stored_figure_reads_at_the_smallest_font_in_the_book(notebook):
    """At ≥ 100 dpi, and no wider than the book shows it unscaled at the smallest font."""
    widest = style.widest_figure_pixels()
    for cell, width, dpi in _pngs(notebook):
        assert dpi is not None and dpi >= 100, f"cell {cell}: a figure at {dpi} dpi"
        assert width <= widest, (f"cell {cell}: a figure {width} px wide; the book shows "
                                 f"{style.BOOK_WIDTH_PX} px, so its {style.SMALLEST_FONT}-pt text "
                                 f"would read at {style.SMALLEST_FONT * widest / width:.1f} pt")


def test_no_figure_is_asked_wider_than_the_book_shows_it():
    sources = [(p.stem, c) for p in NOTEBOOKS for c in code_cells(p)]
    sources += [(m.name, m.read_text()) for m in (ROOT / "hydrolab" / "course").glob("*.py")]
    wide = [(name, w) for name, src in sources for w in map(float, FIGSIZE.findall(src))
            if w > style.widest_figure_inches()]
    assert not wide, f"figures wider than {style.widest_figure_inches():.2f} in: {wide}"
