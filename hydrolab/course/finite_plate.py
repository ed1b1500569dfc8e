"""The paper's plates on the model ladder: a scene moved to another rung, and the figures of
``13_linear_validity`` §5b (the probes' histories on the rungs, the deformed plate of two rungs
side by side at true scale, coloured by the concentration).

A result here is a :class:`hydrolab.io.Result`: kept times ``times`` (nt,) s, ``nodes``
(n, 2) m, ``cells`` (n_el, nodes per cell), ``u`` (nt, n, 2) m, ``c`` (nt, n) mol/m³ (the
increment over c0), probe series ``probe(name)`` (nt,).  Results compared in one figure share
the mesh and the kept times (the same scene on two rungs).
"""
from __future__ import annotations

import copy

import matplotlib.pyplot as plt
import numpy as np

from ..io import Result, Scene
from . import plot
from .examples import index_at, load

KMOL = 1e3                    # mol/m³ per kmol/m³
#: the rungs of the ladder, lowest first, and their short names in the figures
RUNGS = {"linear": "rung 0 (linear)", "log-small-strain": "rung 1", "finite-strain": "rung 2"}
#: line styles of the rungs in the histories
DASHES = {"linear": "-", "log-small-strain": "--", "finite-strain": ":"}


def scene_on(name: str, model: str, equilibrium: str | None = None, **time) -> Scene:
    """The course scene ``name`` (``scenes/NAME.toml``) with its top-level ``model`` set,
    its ``[initial] equilibrium`` ("drained" or "undrained") if given, and any ``[time]`` keys
    given (``n_steps=8``, say) replaced; named ``NAME_MODEL`` (and ``_EQUILIBRIUM``)."""
    data = copy.deepcopy(load(name).data)
    data["model"] = model
    data["name"] = f"{name}_{model}" + (f"_{equilibrium}" if equilibrium else "")
    if equilibrium is not None:
        data.setdefault("initial", {})["equilibrium"] = equilibrium
    data["time"].update(time)
    return Scene(data)


def fig_histories(runs: dict, probes, title: str, ax=None, offset: float = 0.0, scale: float = 1.0,
                  ylabel: str = "c (mol/m³)"):
    """(offset + c) · scale at each of ``probes`` against t (s, log axis; t = 0 drawn at a
    tenth of the first step) for ``runs`` {model: Result} (keys of :data:`RUNGS`): a colour
    per probe, a line style per rung (the legend says which).  Draws into ``ax`` if given;
    returns the Axes."""
    from matplotlib.lines import Line2D
    if ax is None:
        _, ax = plt.subplots(figsize=(6.0, 2.8))
    for model, result in runs.items():
        t = np.maximum(result.times, result.times[1] / 10)
        for k, name in enumerate(probes):
            ax.semilogx(t, (offset + result.probe(name)) * scale, DASHES[model], color=f"C{k}")
    keys = [Line2D([], [], color=f"C{k}", label=name) for k, name in enumerate(probes)]
    keys += [Line2D([], [], color="0.2", linestyle=DASHES[m], label=RUNGS[m]) for m in runs]
    ax.legend(handles=keys, fontsize=8, ncol=2)
    ax.set(xlabel="t (s)", ylabel=ylabel)
    ax.set_title(title, fontsize=9)
    ax.grid(lw=0.3)
    return ax


def fig_deformed_rungs(results: dict, times, c0: float, window=(-0.5e-3, 4.5e-3),
                       title: str = "Example 4"):
    """The deformed plate of two (or more) rungs side by side at true scale: a row per time
    of ``times`` (s; the kept time nearest each), a column per entry of ``results`` {model:
    Result}, each panel the mesh displaced by u (not magnified) shaded by c0 + c (kmol/m³, one
    colour scale for all panels), the undeformed boundary dotted, the other rungs' deformed
    boundaries dashed (red) and the probes inside ``window`` marked where they have moved.
    ``window`` (m) is the range of x shown.  Returns the Figure."""
    import matplotlib.tri as mtri
    models = list(results)
    tri = plot.triangles(results[models[0]].cells)
    ks = {m: [index_at(r, t) for t in times] for m, r in results.items()}
    values = [(c0 + r.c[k]) / KMOL for m, r in results.items() for k in ks[m]]
    lo, hi = min(v.min() for v in values), max(v.max() for v in values)
    fig, axes = plt.subplots(len(times), len(models), figsize=(3.0 * len(models) + 1.0, 2.4 * len(times) + 0.4),
                             squeeze=False, sharex=True, sharey=True, layout="constrained")
    shade = None
    for row in range(len(times)):
        for col, model in enumerate(models):
            ax, r, k = axes[row, col], results[model], ks[model][row]
            xy = (r.nodes + r.u[k]) * 1e3
            shade = ax.tripcolor(mtri.Triangulation(xy[:, 0], xy[:, 1], tri), (c0 + r.c[k]) / KMOL,
                                 shading="gouraud", cmap="viridis", vmin=lo, vmax=hi)
            plot.outline(ax, r.nodes, r.cells, facecolor="none", edgecolor="0.1", linewidth=0.9,
                         linestyle=":", boundary_only=True)
            for other in models:
                if other != model:
                    o = results[other]
                    plot.outline(ax, o.nodes, o.cells, o.u[ks[other][row]], 1.0, boundary_only=True,
                                 edgecolor="C3", linewidth=0.9, linestyle="--")
            inside = (r.probe_points[:, 0] >= window[0]) & (r.probe_points[:, 0] <= window[1])
            moved = (r.probe_points + r.probe_u[k]) * 1e3
            ax.plot(moved[inside, 0], moved[inside, 1], "w+", ms=7)
            if row == 0 and col == 0:
                for name, (x, y) in zip(np.array(r.probe_names)[inside], moved[inside]):
                    ax.annotate(name, (x, y), xytext=(4, 4), textcoords="offset points", color="w", fontsize=8)
            ax.set_title(f"{RUNGS[model]}, t = {r.times[k]:.3g} s", fontsize=9)
            ax.label_outer()
    top = max(np.max(r.nodes[:, 1] + r.u[..., 1].max(axis=0)) for r in results.values())
    bottom = min(np.min(r.nodes[:, 1] + r.u[..., 1].min(axis=0)) for r in results.values())
    axes[0, 0].set_xlim(window[0] * 1e3, window[1] * 1e3)
    axes[0, 0].set_ylim(bottom * 1e3 - 0.1, top * 1e3 + 0.1)
    fig.colorbar(shade, ax=axes, label="c0 + c (kmol/m³)", shrink=0.6)
    fig.suptitle(f"{title}, the left end at true scale: undeformed dotted, the other rung dashed", fontsize=9)
    return fig


def largest_difference(a: Result, b: Result) -> dict:
    """Where two runs of one scene differ most, the map's measure of :mod:`hydrolab.verify.validity`
    on the kept times: ``c`` and ``u``, max_t,x |f_b − f_a| / max_t,x |f_a| (u by components),
    and ``c_at`` (k, node): the kept time index and the node of the largest |c_b − c_a|."""
    dc = np.abs(b.c - a.c)
    return {"c": float(dc.max() / np.abs(a.c).max()),
            "u": float(np.abs(b.u - a.u).max() / np.abs(a.u).max()),
            "c_at": tuple(int(i) for i in np.unravel_index(dc.argmax(), dc.shape))}
