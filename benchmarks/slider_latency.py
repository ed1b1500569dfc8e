"""Latency of a slider move: solve and redraw, per callback, on this machine (figures printed,
no timed assertions).  Each move is to settings not seen before (no cache hit), drawn into
an existing figure with the Agg backend (the artists are updated in place), and, for
comparison, into a new figure per move (the artists and ticks made afresh: what a callback
that builds its figure each time costs; the notebooks' callbacks no longer do).

    .venv/bin/python benchmarks/slider_latency.py
"""
from __future__ import annotations

import statistics
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from hydrolab.course import interactive as ia, series, stability_view, strip_view  # noqa: E402
from hydrolab.model import Material  # noqa: E402

TARGET = 0.2          # s per move


def timed(draw, moves) -> list[float]:
    out = []
    for move in moves:
        start = time.perf_counter()
        draw(move)
        out.append(time.perf_counter() - start)
    return out


def in_new_figure(values: dict) -> None:
    """A move as the notebook's ``show()`` makes it today: a new figure each time."""
    fig, axes = ia.make_figure()
    ia.draw(fig, axes, ia.settings(**values))
    fig.canvas.draw()
    plt.close(fig)


def main() -> int:
    m = Material()
    fig, axes = ia.make_figure()
    fig_s, ax_s = plt.subplots()
    cases = {
        "12 interactive (layer + plate)": timed(
            lambda v: (ia.draw(fig, axes, ia.settings(**v)), fig.canvas.draw()),
            [{"E": 1e6 + 1e4 * k} for k in range(4)] + [{"nu": 0.2}, {"D": 1e-9},
             {"c_b": 35.0}, {"dt": 700.0}, {"n": 14}, {"scheme": "crank-nicolson"},
             {"scheme": "bdf2", "capacity": "consistent"}]),
        "12 interactive, a new figure per move (not used)": timed(
            in_new_figure, [{"E": 1.1e6 + 1e4 * k} for k in range(4)] + [{"nu": 0.25},
                            {"D": 1.1e-9}, {"c_b": 45.0}, {"dt": 800.0}, {"n": 16}]),
        "02 exact series (terms, S)": timed(
            lambda v: (series.draw(ax_s, *v, m.D, 2e-3), fig_s.canvas.draw()),
            [(k, 1.0 + 0.05 * k) for k in range(1, 12)]),
        "09 strip (loaded width, probe)": timed(
            lambda v: (strip_view.draw(ax_s, *v), fig_s.canvas.draw()),
            [(0.1e-3 * (k + 1), 0.3e-3 * (k + 2)) for k in range(11)]),
        "04/11 step load (dt D/h², θ, capacity)": timed(
            lambda v: (stability_view.draw(ax_s, *v), fig_s.canvas.draw()),
            [(0.05 * 1.3**k, 1.0 - 0.05 * (k % 5), ("consistent", "lumped")[k % 2])
             for k in range(11)]),
    }
    print(f"| view | moves | median (ms) | max (ms) | target {TARGET * 1e3:.0f} ms |")
    print("|---|---|---|---|---|")
    for name, t in cases.items():
        med = statistics.median(t)
        print(f"| {name} | {len(t)} | {med * 1e3:.0f} | {max(t) * 1e3:.0f} | "
              f"{'met' if med < TARGET else 'not met'} (median) |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
