"""``python -m hydrolab.verify.pairs [SECONDS]``: write ``COMBINATIONS.md`` and the combination
block of ``docs/combinations.md`` (``SECONDS``: the measured time of the runs to quote, default the one
quoted now)."""
import re
import sys
from pathlib import Path

from .table import BEGIN, page, page_block, summary

ROOT = Path(__file__).resolve().parents[3]


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    readme = (ROOT / "docs" / "combinations.md").read_text()
    quoted = re.search(r"about (\d+) s of one core", readme) if BEGIN in readme else None
    seconds = float(argv[0]) if argv else float(quoted.group(1)) if quoted else 0.0
    block = summary(seconds)
    readme = readme.replace(page_block(readme), block) if BEGIN in readme else readme + "\n" + block + "\n"
    (ROOT / "docs" / "combinations.md").write_text(readme)
    (ROOT / "COMBINATIONS.md").write_text(page())
    print(f"wrote docs/combinations.md's block and COMBINATIONS.md ({seconds:.0f} s quoted)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
