"""Every number the prose of a notebook quotes is computed in that notebook: it appears in a
code cell (a Checks assertion such as ``quoted(value, "0.41")``, a formula) or in a stored
output, or it is listed in ``tests/prose_numbers.toml`` with where it comes from instead: the
paper (its Table 1 and text), a closed form derived in the cell beside it, a reference to a
numbered part of the course, a setting the student chooses (a slider's notch), or a stored
measurement the notebook describes as such ("at the time of writing").  A quoted measurement that nothing computes fails, and so does a listed
number that the prose no longer quotes (the list cannot go stale)."""
import json
import re
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
LISTED = tomllib.loads((Path(__file__).parent / "prose_numbers.toml").read_text())
KINDS = {"paper", "theory", "reference", "setting", "at the time of writing"}
#: a decimal number (an integer says little: counts, equation and figure numbers)
NUMBER = re.compile(r"(?<![\w.§])(\d+\.\d+)(?![\w.])")
#: words that make the number after them a reference to a part of the course or of the paper
REFERENCE = re.compile(r"(§|Exercises?|Sections?|Figs?\.|Eqs?\.|notebook|Table)\s*\(?$")


def _computed(cells) -> str:
    """The code and the stored outputs of a notebook, as one text."""
    parts = []
    for c in cells:
        if c["cell_type"] == "code":
            parts.append("".join(c["source"]))
            for out in c.get("outputs", []):
                parts.append("".join(out.get("text", "")))
                parts += ["".join(v) for k, v in out.get("data", {}).items() if k.startswith("text/")]
    return "\n".join(parts)


def quoted_numbers(cells) -> list[tuple[str, str]]:
    """(number, its context) of every decimal number in the prose, headings left out."""
    found = []
    for c in cells:
        if c["cell_type"] != "markdown":
            continue
        text = "\n".join(l for l in "".join(c["source"]).splitlines() if not l.startswith("#"))
        for m in NUMBER.finditer(text):
            if not REFERENCE.search(text[max(0, m.start() - 14):m.start()]):
                found.append((m.group(1), " ".join(text[max(0, m.start() - 40):m.end() + 20].split())))
    return found


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda p: p.stem)
def test_every_number_the_prose_quotes_is_computed_or_its_source_named(notebook):
    cells = json.loads(notebook.read_text())["cells"]
    computed, listed = _computed(cells), LISTED.get(notebook.stem, {})
    assert set(listed.values()) <= KINDS, set(listed.values()) - KINDS
    missing = [(n, where) for n, where in quoted_numbers(cells) if n not in computed and n not in listed]
    assert not missing, "quoted in the prose, computed nowhere in the notebook:\n" + "\n".join(
        f"  {n}: ...{where}..." for n, where in missing)


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda p: p.stem)
def test_every_listed_number_is_still_quoted(notebook):
    cells = json.loads(notebook.read_text())["cells"]
    quoted = {n for n, _ in quoted_numbers(cells)}
    for n in LISTED.get(notebook.stem, {}):
        assert n in quoted, f"{n} is listed but the prose no longer quotes it"
