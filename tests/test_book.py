"""The course book (``make book``) in a real headless browser, offline: every page loads
without console errors or requests off this machine, math renders, search finds a term,
internal links resolve, and every figure of the notebooks is on its page.

Needs Debian's Chromium (``.ci/run`` installs it), playwright and the book extra.
"""
import functools
import http.server
import json
import re
import shutil
import sys
import threading
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlparse

import pytest

pytestmark = pytest.mark.xdist_group("test_book")  # one worker: module set-ups made once

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
FLAGS = ["--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync"]


def _builder():
    pytest.importorskip("myst_nb", reason="pip install 'hydrolab[book]'")
    sys.path.insert(0, str(ROOT / "book"))
    import build
    return build


@pytest.fixture(scope="module")
def book(tmp_path_factory):
    """The student edition (what ``make book`` builds): every browser check runs on it."""
    return _builder().build(tmp_path_factory.mktemp("book") / "html").parent


@pytest.fixture(scope="module")
def instructor_book(tmp_path_factory):
    return _builder().build(tmp_path_factory.mktemp("book") / "html", "instructor").parent


@pytest.fixture(scope="module")
def site(book):
    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass
    handler = functools.partial(Quiet, directory=str(book))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    yield f"http://127.0.0.1:{server.server_address[1]}/"
    server.shutdown()


@pytest.fixture(scope="module")
def browser():
    if CHROMIUM is None:
        pytest.skip("no Chromium: install Debian's browser with `apt-get install chromium`")
    pytest.importorskip("playwright", reason="pip install playwright (the web extra)")
    from playwright.sync_api import sync_playwright
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=FLAGS)
        yield b
        b.close()


def visit(browser, url: str, ready: str | None = None):
    """Open ``url``; returns (page, console errors, requests that left 127.0.0.1)."""
    from playwright.sync_api import TimeoutError as PlaywrightTimeout
    page = browser.new_page()
    errors, outside = [], []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("request", lambda r: outside.append(r.url)
            if urlparse(r.url).hostname not in (None, "127.0.0.1") and
            not r.url.startswith("data:") else None)
    page.route(re.compile(r"^https?://(?!127\.0\.0\.1)"), lambda route: route.abort())
    page.goto(url, wait_until="load", timeout=120_000)
    if ready:
        page.wait_for_selector(ready, state="attached", timeout=60_000)
    page.evaluate("() => window.MathJax?.startup?.promise ?? true")     # math typeset (fonts asked)
    try:
        page.wait_for_load_state("networkidle", timeout=10_000)
    except PlaywrightTimeout:
        # now and then (1 page in 17 of a CI run: 38 s against 4-8 s) a local connection to the
        # test's HTTP server stays open after the page has loaded and typeset its math: every
        # request is recorded when it is made, so the checks still see all the page asked for
        pass
    return page, errors, outside


@pytest.mark.parametrize("name", ["index"] + [p.stem for p in NOTEBOOKS])
def test_every_page_loads_offline_without_console_errors(browser, site, name):
    page, errors, outside = visit(browser, f"{site}{name}.html")
    assert not errors, errors
    assert not outside, f"requests off this machine: {outside}"
    assert page.locator("nav.bd-links a").count() >= len(NOTEBOOKS)     # the table of contents
    page.close()


def test_math_renders(browser, site):
    page, errors, _ = visit(browser, f"{site}04_fe_1d.html", ready="mjx-container")
    spans = page.locator(".math").count()               # the math Sphinx wrote, inline and display
    assert spans > 20 and page.locator("mjx-container").count() >= spans
    assert page.locator("mjx-merror").count() == 0 and not errors
    page.close()


def test_search_finds_a_term(browser, site):
    page, errors, _ = visit(browser, f"{site}search.html?q=Crank", ready="#search-results li")
    hits = page.locator("#search-results li a").all_inner_texts()
    assert any("11" in h or "stability" in h.lower() for h in hits), hits
    assert not errors
    page.close()


class _Links(HTMLParser):
    def __init__(self):
        super().__init__()
        self.links, self.images = [], []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "a" and a.get("href"):
            self.links.append(a["href"])
        if tag == "img" and a.get("src"):
            self.images.append(a["src"])


def _parse(path: Path) -> _Links:
    p = _Links()
    p.feed(path.read_text(encoding="utf-8"))
    return p


def test_no_broken_internal_link(book):
    broken = []
    for page in book.rglob("*.html"):                  # the reference pages in docs/ too
        for href in _parse(page).links:
            target = urlparse(href)
            if target.scheme or href.startswith(("#", "mailto:")):
                continue
            path = (page.parent / unquote(target.path)).resolve()
            if not path.exists():
                broken.append(f"{page.name} -> {href}")
    assert not broken, broken


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda p: p.stem)
def test_every_figure_is_on_its_page(book, notebook):
    cells = _builder().student_version(notebook).cells                # what the book shows
    figures = sum("image/png" in o.get("data", {}) for c in cells for o in c.get("outputs", []))
    images = [src for src in _parse(book / f"{notebook.stem}.html").images
              if "_images/" in src]
    assert len(images) >= figures
    for src in images:
        assert (book / unquote(src)).stat().st_size > 1000, src


class _Text(HTMLParser):
    """The text a page shows (tags dropped, entities decoded): highlighted code reads as its
    source again."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.parts = []

    def handle_data(self, data):
        self.parts.append(data)


def _text(path: Path) -> str:
    p = _Text()
    p.feed(path.read_text(encoding="utf-8"))
    return "".join(p.parts)


def _between(source: str, begin: str, end: str) -> list[str]:
    """The lines of ``source`` between the markers ``### BEGIN ...`` and ``### END ...``."""
    out, inside = [], False
    for line in source.splitlines():
        if line.strip() == f"### {begin}":
            inside = True
        elif line.strip() == f"### {end}":
            inside = False
        elif inside:
            out.append(line.strip())
    return out


def _answers(notebook: Path) -> list[str]:
    """The lines only the instructor's notebook has: those of its solutions and hidden tests
    (at least 12 characters) that no cell of the student version also has."""
    cells = json.loads(notebook.read_text())["cells"]
    sources = ["".join(c["source"]) for c in cells if c["cell_type"] == "code"]
    lines = {line for src in sources for line in _between(src, "BEGIN SOLUTION", "END SOLUTION")
             + _between(src, "BEGIN HIDDEN TESTS", "END HIDDEN TESTS") if len(line) >= 12}
    student = "\n".join(c.source for c in _builder().student_version(notebook).cells)
    return sorted(line for line in lines if line not in student)


def _notebook_text(path: Path) -> str:
    """What a downloaded notebook holds, decoded: every cell's source and its outputs' text (not
    the JSON file's text, whose escaped quotes would make a visible line look like another)."""
    cells = json.loads(path.read_text())["cells"]
    return "\n".join("".join(c["source"]) + "".join(
        "".join(o.get("text", "")) + "".join("".join(v) for k, v in o.get("data", {}).items()
                                            if k.startswith("text/"))
        for o in c.get("outputs", [])) for c in cells)


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda p: p.stem)
def test_the_student_book_holds_no_answer_and_the_instructor_book_all(book, instructor_book, notebook):
    """Every line of a solution or a hidden test is absent from the student page (its text and
    the notebook its download button gives) and present on the instructor's page; nbgrader's
    markers and the answers' outputs neither."""
    answers = _answers(notebook)
    if not answers:
        pytest.skip("no exercise")
    page, source = _text(book / f"{notebook.stem}.html"), _notebook_text(book / "_sources" / notebook.name)
    assert [a for a in answers if a in page or a in source] == []
    assert "BEGIN SOLUTION" not in page + source and "HIDDEN TESTS" not in page + source
    teacher = _text(instructor_book / f"{notebook.stem}.html")
    assert [a for a in answers if a not in teacher] == []


def test_launch_links_only_in_the_instructor_book_and_on_the_branch_main(book, instructor_book):
    """Binder opens the repository (the instructor's notebooks): only the instructor edition
    links to it, on the repository's branch; both editions offer the page's notebook."""
    page = "04_fe_1d.html"
    student, teacher = [(b / page).read_text() for b in (book, instructor_book)]
    assert "mybinder.org" not in student and "master" not in student + teacher
    links = re.findall(r'href="(https://mybinder\.org/[^"]+)"', teacher)
    assert links and all("/main?" in link for link in links), links
    for b in (book, instructor_book):
        assert 'href="_sources/04_fe_1d.ipynb"' in (b / page).read_text()
        assert f"{'student' if b == book else 'instructor'} edition" in _text(b / "index.html")


def test_the_course_page_counts_the_answer_lines_the_book_test_checks():
    from pages import flat
    _builder()
    readme = flat("course")
    total = sum(len(_answers(p)) for p in NOTEBOOKS)
    assert f"no line of any solution or hidden test ({total} lines of at least 12" in readme


def test_a_book_is_published_whole_or_not_at_all(tmp_path, monkeypatch):
    """The new book replaces the old one as a whole (no stale page kept), a copy that fails
    half way leaves the old book and no hidden half copy, and a symlink is refused."""
    sys.path.insert(0, str(ROOT / "book"))
    import build
    stage, out = tmp_path / "stage", tmp_path / "book"
    stage.mkdir()
    (stage / "index.html").write_text("new")
    out.mkdir()
    (out / "index.html").write_text("old")
    (out / "stale.html").write_text("old")
    real = build.shutil.copytree

    def half(src, dst, **kw):
        (Path(dst) / "index.html").write_text("half")
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(build.shutil, "copytree", half)
    with pytest.raises(OSError):
        build._publish(stage, out)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["book", "stage"]
    assert (out / "index.html").read_text() == "old"
    monkeypatch.setattr(build.shutil, "copytree", real)
    build._publish(stage, out)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["book", "stage"]
    assert sorted(p.name for p in out.iterdir()) == ["index.html"] and (out / "index.html").read_text() == "new"
    (tmp_path / "elsewhere").mkdir()
    (tmp_path / "link").symlink_to(tmp_path / "elsewhere")
    with pytest.raises(ValueError, match="is a symbolic link"):
        build._publish(stage, tmp_path / "link")
    assert list((tmp_path / "elsewhere").iterdir()) == []
