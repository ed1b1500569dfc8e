"""Latency of a slider move as a student sees it: the interactive notebook served by Voilà
(as the course page, docs/course.md, starts it), in headless Chromium, from a key press on a slider to the new
figure in the page (kernel round trip, solve, redraw, PNG, transfer).  Every move is to
settings not seen before.  Figures are printed; nothing is asserted.

    .venv/bin/python benchmarks/voila_latency.py [moves] [--json]
"""
from __future__ import annotations

import json
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
from voila_server import CHANGED, CHROMIUM, FIGURE, FLAGS, open_page, served  # noqa: E402

TARGET = 0.1          # s per move, median


def moves(page, n: int, per_slider: int = 4) -> list[float]:
    """Seconds from each of ``n`` key presses to the figure's change: ``per_slider`` steps up
    on each slider in turn (every move to new settings, none at the end of a slider's range)."""
    sliders = page.locator(".widget-slider .noUi-handle")
    sliders.first.wait_for(timeout=120_000)
    image = page.locator(FIGURE).last
    image.wait_for(timeout=120_000)
    out = []
    for k in range(n):
        if k % per_slider == 0:
            sliders.nth(k // per_slider).focus()
        before = image.get_attribute("src")
        start = time.perf_counter()
        page.keyboard.press("ArrowRight")
        page.wait_for_function(CHANGED, arg=before, timeout=60_000, polling=10)
        out.append(time.perf_counter() - start)
    return out


def main(n: int = 12, as_json: bool = False) -> int:
    """Prints the table (``as_json``: one JSON line with the moves' seconds instead)."""
    from playwright.sync_api import sync_playwright
    if CHROMIUM is None:
        print("no Chromium: apt-get install chromium")
        return 1
    with served() as server, sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=FLAGS)
        page = open_page(browser, server)
        t = moves(page, n)
        browser.close()
    first, rest = t[0], t[1:]
    if as_json:
        print(json.dumps({"first_s": first, "rest_s": rest, "median_s": statistics.median(rest)}))
        return 0
    print(f"| view | moves | first (ms) | median of the rest (ms) | max of the rest (ms) | "
          f"target {TARGET * 1e3:.0f} ms |")
    print("|---|---|---|---|---|---|")
    med = statistics.median(rest)
    print(f"| 12 interactive in Voilà + Chromium | {n} | {first * 1e3:.0f} | {med * 1e3:.0f} | "
          f"{max(rest) * 1e3:.0f} | {'met' if med < TARGET else 'not met'} (median) |")
    return 0


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if a != "--json"]
    sys.exit(main(int(args[0]) if args else 12, "--json" in sys.argv[1:]))
