"""The README is the front door: short enough to read in five minutes, and every page it sends
a reader to exists and is in the book; every reference page of ``docs/`` is reachable from it
and from the book's table of contents."""
import re

from pages import DOCS, ROOT, text

LINK = re.compile(r"\]\((docs/[a-z_]+\.md)\)")


def _toctree_pages() -> set[str]:
    index = (ROOT / "book" / "index.md").read_text()
    return set(re.findall(r"^docs/([a-z_]+)$", index, re.M))


def test_the_readme_is_under_150_lines_and_holds_the_two_commands():
    readme = text("README")
    assert len(readme.splitlines()) <= 150
    assert "    make demo" in readme and "    make test" in readme


def test_every_page_the_readme_links_exists_and_is_in_the_book():
    linked = set(LINK.findall(text("README")))
    assert linked, "the README links no reference page"
    missing = [p for p in linked if not (ROOT / p).is_file()]
    assert not missing, f"the README links pages that do not exist: {missing}"
    assert {p[len("docs/"):-len(".md")] for p in linked} <= _toctree_pages()


def test_every_reference_page_is_linked_from_the_readme_and_in_the_book():
    pages = {p.stem for p in DOCS.glob("*.md")}
    linked = {p[len("docs/"):-len(".md")] for p in LINK.findall(text("README"))}
    assert pages == _toctree_pages(), "docs/ and the book's Reference toctree differ"
    assert pages == linked, f"reference pages the README does not link: {sorted(pages - linked)}"


def test_links_between_reference_pages_resolve():
    for page in DOCS.glob("*.md"):
        for target in re.findall(r"\]\(([a-z_]+\.md)\)", page.read_text()):
            assert (DOCS / target).is_file(), f"{page.name} links {target}, which does not exist"
