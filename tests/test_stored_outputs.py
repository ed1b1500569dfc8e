"""What a reader of the stored notebooks (and of the book made from them) sees: no error output
and no traceback in any cell, and the sections in order: numbered sections ascending, an
appendix after them, the Checks after the numbered sections of the main line."""
import json
import re
from pathlib import Path

import pytest

NOTEBOOKS = sorted((Path(__file__).resolve().parent.parent / "notebooks").glob("*.ipynb"))
SECTION = re.compile(r"^## (\d+)([a-z]?)\.", re.M)


def _cells(path):
    return json.loads(path.read_text())["cells"]


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda p: p.stem)
def test_no_stored_output_holds_an_error_or_a_traceback(notebook):
    bad = []
    for i, cell in enumerate(_cells(notebook)):
        for out in cell.get("outputs", []):
            text = "".join(out.get("text", "")) + "".join(out.get("data", {}).get("text/plain", ""))
            if out.get("output_type") == "error" or "Traceback (most recent call last)" in text:
                bad.append(i)
    assert not bad, f"cells {bad} store an error or a traceback"


def _headings(path):
    """((cell index, line index), heading line) of every level-2 heading of the markdown cells,
    in reading order."""
    return [((i, k), line) for i, c in enumerate(_cells(path)) if c["cell_type"] == "markdown"
            for k, line in enumerate("".join(c["source"]).splitlines()) if line.startswith("## ")]


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda p: p.stem)
def test_sections_come_in_order_with_the_checks_after_the_main_line(notebook):
    heads = _headings(notebook)
    numbered = [(i, (int(m[1]), m[2])) for i, h in heads if (m := SECTION.match(h))]
    keys = [k for _, k in numbered]
    assert keys == sorted(keys) and len(set(keys)) == len(keys), f"sections out of order: {keys}"
    checks = [i for i, h in heads if h.strip() == "## Checks"]
    appendix = [i for i, h in heads if h.startswith("## Appendix")]
    main_end = max((i for i, _ in numbered), default=(-1, -1))
    assert all(i > main_end for i in checks), "the Checks come before a numbered section"
    assert all(i > main_end for i in appendix), "the appendix comes before a numbered section"
