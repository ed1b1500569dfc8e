"""How much memory a scene will need, estimated from its numbers before anything is built.

Parts (bytes): the mesh (coordinates, cells), assembly (one COO triplet per pair of element
dofs: 24 bytes each, the peak while a block is summed), the step matrices' factors
(nested-dissection fill of a 2D mesh, measured on Q4/Q9/T3 meshes of 10³–3·10⁵ unknowns at
5–8 N log2 N entries: 10 N log2 N at 16 bytes; one factor is kept at a time, BDF2 releasing
its backward-Euler start before its own step is factored), and the kept time levels (u and c at each, twice: the run's lists and the
result's arrays).  The estimate is meant to be within a factor of two, on the high side.
"""
from __future__ import annotations

import math
import os

from ..fem.elements import ELEMENTS

GIB = 2.0**30


def available() -> float:
    """Memory available to a new computation (bytes): MemAvailable of /proc/meminfo, else
    the physical memory."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024
    except OSError:
        pass
    return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))


def _sizes(geometry: dict) -> tuple[int, int, int, int]:
    """(nodes, cells, nodes per cell, dim) of the scene's mesh, from its numbers alone."""
    kind = geometry.get("kind")
    if kind == "line":
        el = ELEMENTS.get(geometry.get("element", "line2"), ELEMENTS["line2"])
        n_el = int(geometry.get("n_el", 1))
        return el.order * n_el + 1, n_el, el.nen, 1
    el = ELEMENTS.get(geometry.get("element", "q4"), ELEMENTS["q4"])
    nx, ny = int(geometry.get("nx", 1)), int(geometry.get("ny", 1))
    n_nodes = (el.order * nx + 1) * (el.order * ny + 1)
    n_cells = nx * ny * (2 if el.split else 1)
    return n_nodes, n_cells, el.nen, 2


def estimate(data: dict) -> dict:
    """Estimated bytes per part of the scene ``data`` (the TOML tables); see the module
    docstring.  Numbers that are missing or of the wrong type count as 1 (validation, which
    follows, names them)."""
    try:
        n_nodes, n_cells, nen, dim = _sizes(data.get("geometry", {}))
        t = data.get("time", {})
        n_steps = max(int(t.get("n_steps", 1)), 1)
        every = max(int(data.get("output", {}).get("every", 1)), 1)
    except (TypeError, ValueError):
        return {}
    unknowns = (dim + 1) * n_nodes
    pairs = ((dim + 1) * nen) ** 2 * n_cells
    kept = n_steps // every + 2
    return {"mesh": 8.0 * (dim * n_nodes + nen * n_cells),
            "assembly": 24.0 * pairs,
            "factors": 16.0 * 10 * unknowns * math.log2(max(unknowns, 2)),
            "time levels": 2 * 8.0 * kept * unknowns}


def check(data: dict, where: str, limit: float | None = None) -> None:
    """Refuse (MemoryError naming the estimate, its largest part and the limit) a scene that
    would need more than ``limit`` bytes (default: the memory available now)."""
    parts = estimate(data)
    if not parts:
        return
    need, limit = sum(parts.values()), available() if limit is None else float(limit)
    if need > limit:
        worst = max(parts, key=parts.get)
        raise MemoryError(f"{where}: the scene needs about {need / GIB:.3g} GiB (the largest "
                          f"part, {worst}, {parts[worst] / GIB:.3g} GiB) and the limit is "
                          f"{limit / GIB:.3g} GiB; use a coarser mesh, fewer or thinned time "
                          "levels (output.every), or raise the limit (--memory-limit)")
