"""The reference pages of ``docs/`` (also the book's last part), where the figures the tests
hold are quoted; the README is the front door and quotes few.

>>> "Mandel" in flat("gallery")
True
"""
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


def path(name: str) -> Path:
    """``docs/NAME.md``; ``name`` "README" is the front page."""
    return ROOT / "README.md" if name == "README" else DOCS / f"{name}.md"


def text(name: str) -> str:
    return path(name).read_text()


def flat(name: str) -> str:
    """The page's text with every run of white space one blank (line breaks do not matter)."""
    return " ".join(text(name).split())
