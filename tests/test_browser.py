"""The interactive notebook served by Voilà, in a real headless browser: the page loads, a
slider moves, and the figure changes.

Needs Debian's Chromium (``apt-get install chromium``; ``.ci/run`` installs it) and the
Python packages voila and playwright (the ``lab`` extra, which ``make test`` installs).
Playwright drives the system browser; it downloads none of its own.
"""
import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def voila_url():
    if CHROMIUM is None:
        pytest.skip("no Chromium: install Debian's browser with `apt-get install chromium`")
    pytest.importorskip("playwright", reason="pip install playwright (the lab extra)")
    voila = Path(sys.executable).parent / "voila"
    if not voila.exists():
        pytest.skip("no voila: pip install voila (the lab extra)")
    port = _free_port()
    proc = subprocess.Popen([str(voila), str(ROOT / "notebooks" / "12_interactive.ipynb"),
                             f"--port={port}", "--no-browser", "--Voila.ip=127.0.0.1"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=ROOT)
    url = f"http://127.0.0.1:{port}/"
    deadline = time.time() + 60
    while time.time() < deadline:
        try:
            urllib.request.urlopen(url, timeout=2)
            break
        except OSError:
            time.sleep(0.5)
    else:
        proc.kill()
        pytest.fail("voila did not answer within 60 s")
    yield url
    proc.terminate()
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()


def test_slider_move_changes_the_figure(voila_url, tmp_path):
    from playwright.sync_api import sync_playwright
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=FLAGS)
        page = browser.new_page(viewport={"width": 1200, "height": 1600})
        page.goto(voila_url, timeout=120_000)
        handle = page.locator(".widget-slider .noUi-handle").first
        handle.wait_for(timeout=120_000)
        image = page.locator(".widget-output img").last
        image.wait_for(timeout=120_000)
        before = image.get_attribute("src")
        # one figure of the model on the page: the live one (no static copy above it)
        figures = page.locator(".jp-OutputArea-output img").count()
        handle.focus()
        for _ in range(3):
            page.keyboard.press("ArrowRight")
        page.wait_for_function(
            "s => { const i = [...document.querySelectorAll('.widget-output img')].pop();"
            " return i && i.src !== s; }", arg=before, timeout=60_000)
        after = image.get_attribute("src")
        page.screenshot(path=str(tmp_path / "after.png"))
        browser.close()
    assert figures == 1, f"{figures} figures on the page"
    assert before.startswith("data:image/png") and after.startswith("data:image/png")
    assert after != before
