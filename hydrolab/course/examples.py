"""Reproduce the paper's four examples: run the scenes, write the figures and a summary.

``hydrolab reproduce --out DIR`` (what ``make demo`` runs) writes, for each example, its
``.npz`` and XDMF results and the figures that correspond to the paper's, and prints a summary
table: the numbers the paper reports beside the computed ones, each row marked with what it is
worth.  Example 4's balance and S2's peak are *calibrated* (the scene's loaded width and S2's
position were fitted to them); its time scales are *predicted* from Table 1 with brackets
derived below, which the fit did not fix.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from ..io import Result, Scene, run, write_results
from ..io.scene import SCENES
from ..io.outputs import ResultsLock, check_output_dir
from . import plot
from .example4 import EX4_TOLERANCE, example4_measured, example4_predictions, within
from .figures import save

EXAMPLES = ("example1_free_swelling", "example2_constrained_ends", "example3_traction",
            "example4_symmetric_load")
KMOL = 1e3                    # mol/m³ per kmol/m³


def load(name: str) -> Scene:
    """The scene ``scenes/<name>.toml``."""
    return Scene.from_toml(SCENES / f"{name}.toml")


def index_at(result: Result, t: float) -> int:
    """Index of the kept time closest to t (s)."""
    return int(np.argmin(np.abs(result.times - t)))


def magnification(result: Result, fraction: float = 0.08) -> float:
    """Scale that makes the largest displacement ``fraction`` of the plate's height, or 1
    when the displacements are already that large (true scale)."""
    height = np.ptp(result.nodes[:, 1])
    return max(1.0, fraction * height / max(np.abs(result.u).max(), 1e-300))


def fig_deformed(result: Result, times, title: str):
    """Deformed shapes (magnified) over the undeformed outline: Figs. 2, 4, 7."""
    scale = magnification(result)
    fig, axes = plt.subplots(len(times), 1, figsize=(6, 2.0 * len(times) + 0.4), squeeze=False)
    for ax, t in zip(axes[:, 0], times):
        k = index_at(result, t)
        plot.outline(ax, result.nodes, result.cells, result.u[k], scale, edgecolor="C0")
        plot.outline(ax, result.nodes, result.cells, facecolor="none", edgecolor="0.2",
                     linewidth=0.9, linestyle=":", boundary_only=True)
        ax.set_title(f"{title}, t = {result.times[k]:.3g} s, displacement x {scale:.3g}", fontsize=8)
    fig.tight_layout()
    return fig


def fig_contour(result: Result, t: float, values, label: str, title: str):
    """Contours of a nodal field at time t: Figs. 5, 8, 11, 12."""
    fig, ax = plt.subplots(figsize=(6.5, 2.0))
    k = index_at(result, t)
    plot.contour(ax, result.nodes, result.cells, values(k), label)
    ax.set_title(f"{title}, t = {result.times[k]:.3g} s", fontsize=8)
    fig.tight_layout()
    return fig


def fig_histories(result: Result, field: str, label: str, title: str, scale=1.0, offset=0.0):
    """Time histories at the sample points: Figs. 9, 13, 14."""
    fig, ax = plt.subplots(figsize=(5, 3))
    series = {}
    for name in result.probe_names:
        v = result.probe(name, "c" if field == "c" else "u")
        v = v if field == "c" else v[:, 0] if field == "ux" else v[:, 1]
        series[name] = (v + offset) * scale
    t = np.maximum(result.times, result.times[1] / 10)
    plot.histories(ax, t, series, label)
    ax.set_title(title, fontsize=8)
    fig.tight_layout()
    return fig


def figures(results: dict, out: Path) -> list[Path]:
    """The paper's result figures from the four runs."""
    r1, r2, r3, r4 = (results[n] for n in EXAMPLES)
    c0 = load(EXAMPLES[0]).problem.material.c0
    c_abs = lambda r: (lambda k: (r.c[k] + c0) / KMOL)
    figs = {
        "fig02_example1_swelling": fig_deformed(r1, [1e3, 1e4, 1e5], "Example 1"),
        "fig04_example2_swelling": fig_deformed(r2, [1e5], "Example 2"),
        "fig05_example2_uy": fig_contour(r2, 1e5, lambda k: r2.u[k][:, 1] * 1e6, "u_y (µm)", "Example 2"),
        "fig07_example3_deformed": fig_deformed(r3, [1e5], "Example 3"),
        "fig08_example3_c": fig_contour(r3, 1e5, c_abs(r3), "c (kmol/m³)", "Example 3"),
        "fig09_example3_histories": fig_histories(r3, "c", "c (kmol/m³)", "Example 3",
                                                  1 / KMOL, c0),
        "fig11_example4_c": fig_contour(r4, 1e5, c_abs(r4), "c (kmol/m³)", "Example 4"),
        "fig12_example4_ux": fig_contour(r4, r4.times[-1], lambda k: r4.u[k][:, 0] * 1e6,
                                         "u_x (µm)", "Example 4, balance"),
        "fig13_example4_histories": fig_histories(r4, "c", "c (kmol/m³)", "Example 4",
                                                  1 / KMOL, c0),
        "fig14_example4_ux": fig_histories(r4, "ux", "u_x (µm)", "Example 4", 1e6),
    }
    return [save(f, out / f"{name}.png") for name, f in figs.items()]


def summary(results: dict) -> list[tuple[str, str, str, str, str]]:
    """Rows (quantity, paper, predicted, computed, kind).  ``kind`` says what a row is worth:

    * "calibrated": the scene was fitted to this number (Example 4's loaded width to the
      balance, S2's position to the peak), so agreement holds by construction;
    * "input": a value the scene prescribes;
    * "reproduced": a property of the paper's set-up that the run shows;
    * "predicted": a number no fit fixed, predicted from Table 1 (bracket in the third column,
      see :func:`example4_predictions`), marked "inside" or "OUTSIDE" its bracket and margin.
    """
    r2, r4 = results[EXAMPLES[1]], results[EXAMPLES[3]]
    scene4 = load(EXAMPLES[3])
    c0 = scene4.problem.material.c0
    s1, s2, s3 = ((r4.probe(n) + c0) / KMOL for n in ("S1", "S2", "S3"))
    rows = [("Ex. 2: max |u_x| / max |u_y|", "0 (no horizontal displacement)", "0 (by symmetry)",
             f"{np.abs(r2.u[..., 0]).max() / np.abs(r2.u[..., 1]).max():.1e}", "reproduced"),
            ("Ex. 4: balance concentration (kmol/m³)", "0.17", "-", f"{s3[-1]:.4f}",
             "calibrated: the loaded width was fitted to it"),
            ("Ex. 4: peak at S2 (kmol/m³)", "0.275", "-", f"{s2.max():.3f}",
             "calibrated: S2's position was fitted to it"),
            ("Ex. 4: S1 starts at / falls to (kmol/m³)", "0.6 / 0.17", "-",
             f"{s1[0]:.3f} / {s1[-1]:.4f}", "input / calibrated"),
            ("Ex. 4: S3 rises from / to (kmol/m³)", "0.159 / 0.17", "-",
             f"{s3[0]:.3f} / {s3[-1]:.4f}", "input / calibrated")]
    predicted = example4_predictions(scene4)
    measured = example4_measured(r4, predicted)
    labels = {"s1_half_time": "Ex. 4: S1 half-decay time (s)",
              "s2_peak_time": "Ex. 4: S2 peak time (s)",
              "decay_time": "Ex. 4: slowest symmetric decay time (s)"}
    for key, label in labels.items():
        (low, high), value = predicted[key], measured[key]
        ok = within(value, (low, high), EX4_TOLERANCE[key])
        rows.append((label, "-", f"{low:.5g} to {high:.5g} ±{100 * EX4_TOLERANCE[key]:g}%",
                     f"{value:.5g}", f"predicted ({'inside' if ok else 'OUTSIDE'})"))
    rows += [(f"run time {name} (s)", "-", "-", f"{results[name].wall_time:.2f}", "-")
             for name in EXAMPLES]
    return rows


def format_summary(rows) -> str:
    """The rows of :func:`summary` as an aligned text table."""
    head = ("quantity", "paper", "predicted", "computed", "kind")
    widths = [max(len(r[i]) for r in [head, *rows]) for i in range(len(head) - 1)]
    line = lambda r: "  ".join(f"{v:<{w}}" for v, w in zip(r, widths)) + "  " + r[-1]
    table = [line(head), "-" * (sum(widths) + 2 * len(widths) + max(len(r[-1]) for r in rows))]
    return "\n".join(table + [line(r) for r in rows])


def reproduce(out, progress: bool = True) -> tuple[dict, list]:
    """Run the four examples, write results and figures under ``out``; return results, rows."""
    out = check_output_dir(out)
    results = {}
    for name in EXAMPLES:
        with ResultsLock(out, name):
            results[name] = run(load(name), progress=progress)
            write_results(results[name], out)
    figures(results, out)
    return results, summary(results)
