"""A hydrogel in its bath, drawn before any equation (notebook 01): the polymer network (chains
joined at cross-links), the solvent, the mobile ions in the gel and the bath with its ions,
labelled, with the model's quantities written where they belong: the ion concentration
c̄ = c0 + c in the gel (mol/m³), the reference c0, the bath's concentration, the displacement
u of the network and the flux J·n of ions across the gel's surface.

A schematic, not a result: positions are in the sketch's own units (no metres), drawn from a
seeded generator so that the picture is the same at every run.  Every artist a reader is told
about carries a ``gid`` (:data:`GIDS`), by which the test finds it again.
"""
from __future__ import annotations

import numpy as np

#: the gel before swelling (the dashed outline), as (x0, y0, x1, y1) in the sketch's units
REFERENCE = (1.25, 0.95, 4.55, 3.05)
#: the swollen gel is the reference stretched by this factor about its centre (so u is radial)
STRETCH = 1.16
#: the bath, a rectangle (x0, y0, x1, y1) around the gel
BATH = (0.1, 0.1, 5.7, 4.3)
#: the gid of each drawn part: patches, scatters, the chains and the arrows
GIDS = {"bath": "bath", "gel": "gel", "reference": "gel-reference", "chains": "chains",
        "crosslinks": "crosslinks", "solvent": "solvent", "ions_gel": "ions-gel",
        "ions_bath": "ions-bath", "u": "u", "flux": "flux"}
#: the constituents' labels: {constituent gid: label text}, each pointing at one of its own
LABELS = {"crosslinks": "polymer network: chains\njoined at cross-links (dots)",
          "solvent": "solvent (water), in the gel\nand in the bath",
          "ions-gel": "mobile ions in the gel, at\n"
                      r"concentration $\bar c = c_0 + c$ (mol/m³)",
          "ions-bath": "bath: solvent and its ions, at\n"
                       r"concentration $\bar c_b = c_0 + c_b$"}
ION = dict(marker=r"$\oplus$", s=42, color="C3", linewidths=0.3, zorder=5)
SOLVENT = dict(marker="o", s=7, color="#4a90c8", alpha=0.8, linewidths=0, zorder=2)


def rounded_box(box, radius: float = 0.35, n: int = 6) -> np.ndarray:
    """The outline (4 n, 2) of a box (x0, y0, x1, y1) with rounded corners, counter-clockwise."""
    x0, y0, x1, y1 = box
    centres = [(x1 - radius, y0 + radius), (x1 - radius, y1 - radius),
               (x0 + radius, y1 - radius), (x0 + radius, y0 + radius)]
    out = []
    for k, (cx, cy) in enumerate(centres):
        a = np.linspace(-np.pi / 2 + k * np.pi / 2, k * np.pi / 2, n)
        out.append(np.column_stack([cx + radius * np.cos(a), cy + radius * np.sin(a)]))
    return np.concatenate(out)


def swollen(points, box=REFERENCE, stretch: float = STRETCH) -> np.ndarray:
    """Where points (n, 2) of the reference gel go when it swells: stretched about its centre."""
    centre = np.array([(box[0] + box[2]) / 2, (box[1] + box[3]) / 2])
    return centre + stretch * (np.asarray(points, dtype=float) - centre)


def network(box, rng, shape=(6, 3), inset: float = 0.45):
    """Cross-links (n, 2) on a jittered grid inside ``box``, and the chains as node pairs (m, 2)
    between grid neighbours, plus a free end (m_f, 2) pointing outward from each cross-link on
    the grid's border so that every cross-link joins four chains."""
    nx, ny = shape
    x = np.linspace(box[0] + inset, box[2] - inset, nx)
    y = np.linspace(box[1] + inset, box[3] - inset, ny)
    grid = np.array([(xi, yj) for yj in y for xi in x]) + rng.uniform(-0.1, 0.1, (nx * ny, 2))
    index = lambda i, j: j * nx + i
    pairs = [(index(i, j), index(i + 1, j)) for j in range(ny) for i in range(nx - 1)]
    pairs += [(index(i, j), index(i, j + 1)) for j in range(ny - 1) for i in range(nx)]
    ends = []
    for j in range(ny):
        for i in range(nx):
            for di, dj in ((-1, 0), (1, 0), (0, -1), (0, 1)):
                if not (0 <= i + di < nx and 0 <= j + dj < ny):
                    step = np.array([di, dj]) * 0.3 + rng.uniform(-0.06, 0.06, 2)
                    ends.append((index(i, j), *(grid[index(i, j)] + step)))
    return grid, np.array(pairs), np.array(ends)


def wavy(a, b, rng, n: int = 14) -> np.ndarray:
    """A chain from a to b: the segment with a sinusoidal wiggle (n, 2) that ends on both."""
    s = np.linspace(0.0, 1.0, n)[:, None]
    d = np.asarray(b) - np.asarray(a)
    normal = np.array([-d[1], d[0]]) / max(np.hypot(*d), 1e-12)
    amp = rng.uniform(0.04, 0.08) * rng.choice([-1, 1])
    return a + s * d + amp * np.sin(2 * np.pi * s) * normal


def scatter_inside(rng, n, inside, box, avoid=(), gap: float = 0.16) -> np.ndarray:
    """n points (n, 2) drawn uniformly in ``box`` where ``inside(p)`` holds, at least ``gap``
    from each other and from the points ``avoid`` (k, 2)."""
    taken = [np.asarray(p) for p in avoid]
    out = []
    for _ in range(200 * n):
        p = rng.uniform(box[:2], box[2:])
        if inside(p) and all(np.hypot(*(p - q)) >= gap for q in taken + out):
            out.append(p)
            if len(out) == n:
                break
    return np.array(out).reshape(-1, 2)


def figure(c0: float | None = None, seed: int = 3):
    """The sketch, on a new figure (6.6 × 3.1 in); ``c0`` (mol/m³), when given, is written
    with its value.  Returns the matplotlib Figure; its parts carry the gids of :data:`GIDS`."""
    import matplotlib.pyplot as plt
    from matplotlib.path import Path
    from matplotlib.patches import Polygon
    from matplotlib.collections import LineCollection
    rng = np.random.default_rng(seed)
    fig, ax = plt.subplots(figsize=(6.6, 3.1))
    ref = rounded_box(REFERENCE)
    gel = swollen(ref)
    bath = np.array([(BATH[0], BATH[1]), (BATH[2], BATH[1]), (BATH[2], BATH[3]), (BATH[0], BATH[3])])
    ax.add_patch(Polygon(bath, closed=True, facecolor="#d6eaf8", edgecolor="0.35", lw=1.2, gid=GIDS["bath"]))
    ax.add_patch(Polygon(gel, closed=True, facecolor="#fbeed5", edgecolor="0.2", lw=1.4, gid=GIDS["gel"]))
    ax.add_patch(Polygon(ref, closed=True, fill=False, edgecolor="0.45", lw=0.9, ls="--",
                         gid=GIDS["reference"]))
    in_gel = Path(gel).contains_point
    gbox = (gel[:, 0].min(), gel[:, 1].min(), gel[:, 0].max(), gel[:, 1].max())
    # keep the centre free for the concentration's symbol
    centre = np.array([(gbox[0] + gbox[2]) / 2, (gbox[1] + gbox[3]) / 2])
    text_zone = lambda p: abs(p[0] - centre[0]) < 0.75 and abs(p[1] - centre[1]) < 0.28
    links, pairs, ends = network(gbox, rng)
    chains = [wavy(links[a], links[b], rng) for a, b in pairs]
    chains += [wavy(links[int(k)], np.array([x, y]), rng, n=6) for k, x, y in ends]
    ax.add_collection(LineCollection(chains, colors="#8a5a2b", lw=1.0, zorder=3, gid=GIDS["chains"]))
    ax.scatter(*links.T, s=16, color="#4d2e12", zorder=4, gid=GIDS["crosslinks"])
    ions_gel = scatter_inside(rng, 12, lambda p: in_gel(p, radius=-0.3) and not text_zone(p),
                              gbox, avoid=links, gap=0.3)
    out_gel = Path(swollen(ref, stretch=STRETCH + 0.06)).contains_point
    label_zones = [(BATH[0], BATH[3] - 0.42, 4.7, BATH[3]),             # the bath's own label
                   (gbox[2], 1.7, gbox[2] + 0.75, 2.45)]                # J·n's
    free = lambda p: not any(x0 <= p[0] <= x1 and y0 <= p[1] <= y1 for x0, y0, x1, y1 in label_zones)
    in_bath = lambda p: Path(bath).contains_point(p, radius=-0.3) and not out_gel(p) and free(p)
    ions_bath = scatter_inside(rng, 16, in_bath, BATH, gap=0.35)
    solvent_gel = scatter_inside(rng, 40, lambda p: in_gel(p, radius=-0.15) and not text_zone(p),
                                 gbox, avoid=np.vstack([links, ions_gel]), gap=0.15)
    solvent_bath = scatter_inside(rng, 70, in_bath, BATH, avoid=ions_bath, gap=0.2)
    ax.scatter(*np.vstack([solvent_gel, solvent_bath]).T, gid=GIDS["solvent"], **SOLVENT)
    ax.scatter(*ions_gel.T, gid=GIDS["ions_gel"], **ION)
    ax.scatter(*ions_bath.T, gid=GIDS["ions_bath"], **ION)
    ax.text(*centre, r"$\bar c = c_0 + c$", ha="center", va="center", fontsize=11, zorder=6,
            bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="0.6", alpha=0.9))
    _arrows(ax, ref, gel)
    _labels(ax, {"crosslinks": links, "solvent": solvent_gel, "ions-gel": ions_gel,
                 "ions-bath": ions_bath})
    note = "$c_0$" + (f" = {c0:.0f} mol/m³" if c0 is not None else "") + \
        ": the reference, gel and bath in balance at $t = 0$;  $c$: the increment the model solves for"
    ax.text(BATH[0], BATH[1] - 0.15, note, ha="left", va="top", fontsize=8)
    ax.set_xlim(BATH[0] - 0.05, 10.0)
    ax.set_ylim(BATH[1] - 0.55, BATH[3] + 0.05)
    ax.set_aspect("equal")
    ax.axis("off")
    fig.tight_layout(pad=0.3)
    return fig


def _arrows(ax, ref, gel) -> None:
    """u: a point of the network from the dashed outline to the swollen one; J·n: ions crossing
    the surface from the bath into the gel (the bath richer than the gel), on the top and right."""
    k = int(np.argmin(ref[:, 0] + ref[:, 1]))                   # the lower left corner
    tail, head = ref[k], gel[k]
    ax.annotate("", xy=head, xytext=tail, gid=GIDS["u"], zorder=7,
                arrowprops=dict(arrowstyle="-|>", color="k", lw=1.3, shrinkA=0, shrinkB=0))
    ax.text(*(head + np.array([-0.05, 0.3])), r"$\mathbf{u}$", fontsize=11, ha="right", zorder=7)
    x1, y1 = gel[:, 0].max(), gel[:, 1].max()
    cx = (gel[:, 0].min() + x1) / 2
    for xy, xytext in (((x1 - 0.25, 2.25), (x1 + 0.35, 2.25)), ((cx + 1.0, y1 - 0.25), (cx + 1.0, y1 + 0.4))):
        ax.annotate("", xy=xy, xytext=xytext, gid=GIDS["flux"], zorder=7,
                    arrowprops=dict(arrowstyle="-|>", color="C3", lw=1.6, shrinkA=0, shrinkB=0))
    ax.text(x1 + 0.08, 2.15, r"$\mathbf{J}\cdot\mathbf{n}$", fontsize=10, color="C3", va="top")
    ax.text(BATH[0] + 0.15, BATH[3] - 0.08, r"bath: $\bar c_b = c_0 + c_b$, the gel's value on its surface",
            fontsize=8, ha="left", va="top")


def _labels(ax, parts: dict) -> None:
    """The right-hand column: the four constituents (each pointing at the nearest of its own
    points) and the two arrows' meanings."""
    x, y = 6.05, BATH[3] - 0.25
    for gid, text in LABELS.items():
        anchor = np.array([x, y - 0.2])
        target = parts[gid][np.argmin(np.hypot(*(parts[gid] - anchor).T))]
        ax.annotate(text, xy=target, xytext=(x, y), fontsize=8, va="top", ha="left",
                    gid=f"label-{gid}", zorder=8,
                    arrowprops=dict(arrowstyle="-", color="0.3", lw=0.6, shrinkA=2, shrinkB=3,
                                    relpos=(0, 0.5)))
        y -= 0.68
    ax.text(x, y, r"$\mathbf{u}$: displacement of the network (m)," "\n"
            "from the dashed outline (before swelling)", fontsize=8, va="top", ha="left")
    ax.text(x, y - 0.62, r"$\mathbf{J}\cdot\mathbf{n}$: flux of ions across the surface," "\n"
            r"$\mathbf{J} = -D\nabla c$ (mol/(m²·s))", fontsize=8, va="top", ha="left", color="C3")
