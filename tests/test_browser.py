"""The interactive notebook served by Voilà, in a real headless browser: the page loads, a
slider moves, and the figure changes.

Needs Debian's Chromium (``apt-get install chromium``; ``.ci/run`` installs it) and the
Python packages voila and playwright (the ``lab`` extra, which ``make test`` installs).
Playwright drives the system browser; it downloads none of its own.

Voilà serves the page with the project's template ``hydrolab``
(share/jupyter/voila/templates/hydrolab, found through JUPYTER_PATH): Voilà's ``lab`` template
without its links to Font Awesome on cdn.jsdelivr.net, so that the page works offline.
"""
from urllib.parse import urlparse

import pytest
from voila_server import CHANGED, CHROMIUM, FIGURE, FLAGS, TEMPLATES, VOILA, open_page, served

pytestmark = pytest.mark.xdist_group("test_browser")  # one worker: module set-ups made once

LOCAL_HOSTS = {"127.0.0.1", "localhost"}


@pytest.fixture(scope="module")
def voila():
    if CHROMIUM is None:
        pytest.skip("no Chromium: install Debian's browser with `apt-get install chromium`")
    pytest.importorskip("playwright", reason="pip install playwright (the lab extra)")
    if not VOILA.exists():
        pytest.skip("no voila: pip install voila (the lab extra)")
    try:
        with served() as server:
            yield server
    except RuntimeError as err:
        pytest.fail(str(err))


@pytest.fixture(scope="module")
def moved(voila, tmp_path_factory):
    """One load of the page (a Voilà page load costs 5-17 s, and a stalled one 25 s more on a
    fresh server) and one slider move, recorded for the tests below: the figure's source
    before and after, the figures on the page, every request (websockets too), failed
    request and console error."""
    from playwright.sync_api import sync_playwright
    seen = {"requests": [], "failed": [], "errors": []}

    def listen(page):
        for record in seen.values():
            record.clear()                            # a stalled load's records are dropped
        page.on("request", lambda r: seen["requests"].append(r.url))
        page.on("websocket", lambda ws: seen["requests"].append(ws.url))
        page.on("requestfailed", lambda r: seen["failed"].append(f"{r.url}: {r.failure}"))
        # every console error counts (warnings do not: JupyterLab's module federation warns
        # about shared-module versions it then resolves, and Voilà logs at debug level)
        page.on("console", lambda m: seen["errors"].append(m.text) if m.type == "error" else None)
        page.on("pageerror", lambda e: seen["errors"].append(f"uncaught: {e}"))
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=FLAGS)
        page = open_page(browser, voila, listen)
        handle = page.locator(".widget-slider .noUi-handle").first
        handle.wait_for(timeout=120_000)
        image = page.locator(FIGURE).last
        image.wait_for(timeout=120_000)
        seen["before"] = image.get_attribute("src")
        # one figure of the model on the page: the live one (no static copy above it)
        seen["figures"] = page.locator(".jp-OutputArea-output img").count()
        handle.focus()
        for _ in range(3):
            page.keyboard.press("ArrowRight")
        page.wait_for_function(CHANGED, arg=seen["before"], timeout=60_000)
        seen["after"] = image.get_attribute("src")
        page.screenshot(path=str(tmp_path_factory.mktemp("browser") / "after.png"))
        # whatever a widget loads on use is loaded too
        page.wait_for_load_state("networkidle", timeout=60_000)
        browser.close()
    return seen


def test_slider_move_changes_the_figure(moved):
    assert moved["figures"] == 1, f"{moved['figures']} figures on the page"
    before, after = moved["before"], moved["after"]
    assert before.startswith("blob:") and after.startswith("blob:")     # the image widget's bytes
    assert after != before


def _off_host(url: str) -> bool:
    """A URL that would leave this machine; data: and blob: URLs are in the page itself."""
    parts = urlparse(url)
    if parts.scheme in ("data", "blob", "about"):
        return False
    return parts.hostname not in LOCAL_HOSTS


def test_page_loads_everything_from_this_host(moved):
    """Offline course: no request to another host, no failed request, no console error."""
    assert moved["requests"], "the page made no request at all"
    assert [u for u in moved["requests"] if _off_host(u)] == []
    assert moved["failed"] == []
    assert moved["errors"] == []


def test_voila_error_page_links_nothing_off_host(monkeypatch):
    """Voilà's own pages (errors) go through the template's page.html, not base/page.html."""
    pytest.importorskip("voila")
    import jinja2
    from voila.paths import collect_template_paths
    from voila.utils import create_include_assets_functions
    monkeypatch.setenv("JUPYTER_PATH", str(TEMPLATES))
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(
        collect_template_paths(["voila", "nbconvert"], "hydrolab", prune=True)),
        extensions=["jinja2.ext.i18n"], autoescape=True)
    env.install_null_translations(newstyle=False)
    html = env.get_template("404.html").render(
        status_code=404, status_message="Not Found", base_url="/", theme="light",
        **create_include_assets_functions("hydrolab", "/"))
    assert "404: Not Found" in html
    assert "/voila/templates/hydrolab/static/index.css" in html
    assert "http://" not in html and "https://" not in html and '"//' not in html
