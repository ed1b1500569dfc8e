"""How much memory a scene will need, estimated from its numbers before anything is built.

Parts (bytes): the mesh (coordinates, cells); assembly (one COO triplet per pair of element
dofs: 24 bytes each, the peak while a block is summed); the matrices (the blocks, the step
matrix with its scaled, reduced and upper-triangle copies, the pattern's gathers:
:data:`BYTES_PER_NONZERO` per nonzero of the global pattern, counted from the element's
stencil); the factor (nested-dissection fill, :data:`FACTOR_BYTES` per N log2 N unknowns for
the solver the size chooses; one factor at a time, each step size released when it is done);
the kept time levels (u and c at each, twice: the run's lists and the result's arrays).
Assembly is over before the stepping starts, so the peak is the larger of the two phases
plus the mesh and the time levels (:func:`total`).

The two per-solver factor constants are **fitted**: to the peaks measured on Q4 plates of
10⁴ (qdldl) and 10⁵ unknowns (PARDISO) under a uniform time grid
(``benchmarks/memory_estimate.py``); the same scenes on geometric grids are the check (the
estimate 0.99 and 0.93 of their measured peaks there).  Other elements and solvers are covered
by the same constants, roughly (SuperLU taken at twice qdldl's fill).
"""
from __future__ import annotations

import math
import os

from ..fem.elements import DEFAULT, ELEMENTS

GIB = 2.0**30
BYTES_PER_NONZERO = 64.0       # 5 sparse copies of 12 bytes, and the pattern's gathers
#: bytes per N log2 N of the factor (fitted: module docstring)
FACTOR_BYTES = {"qdldl": 253.0, "pardiso": 189.0, "superlu": 506.0, "lu": 506.0}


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


def sizes(geometry: dict) -> tuple[int, int, int, int]:
    """(nodes, cells, nodes per cell, dim) of the scene's mesh, from its numbers alone."""
    kind = geometry.get("kind")
    el = element_of(geometry)
    if kind == "line":
        n_el = int(geometry.get("n_el", 1))
        return el.order * n_el + 1, n_el, el.nen, 1
    if kind == "quarter_disc":                  # the square's n × n mesh, mapped
        nx = ny = int(geometry.get("n", 1))
    else:
        nx, ny = int(geometry.get("nx", 1)), int(geometry.get("ny", 1))
    square = el if el.split is None else ELEMENTS[el.split[0]]
    pieces = (tuple(range(el.nen)),) if el.split is None else el.split[1]
    dropped = square.nen - len({a for piece in pieces for a in piece})    # q8: the centre
    n_nodes = (square.order * nx + 1) * (square.order * ny + 1) - dropped * nx * ny
    return n_nodes, nx * ny * len(pieces), el.nen, 2


def element_of(geometry: dict):
    """The element a scene's geometry table names (its dimension's default if none; an
    unknown name counts as the default: validation, which follows, names it)."""
    default = DEFAULT[1 if geometry.get("kind") == "line" else 2]
    return ELEMENTS.get(geometry.get("element", default), ELEMENTS[default])


def estimate(data: dict) -> dict:
    """Estimated bytes per part of the scene ``data`` (the TOML tables); see the module
    docstring.  Numbers that are missing or of the wrong type count as 1 (validation, which
    follows, names them)."""
    try:
        n_nodes, n_cells, nen, dim = sizes(data.get("geometry", {}))
        t = data.get("time", {})
        n_steps = max(int(t.get("n_steps", 1)), 1)
        every = max(int(data.get("output", {}).get("every", 1)), 1)
    except (TypeError, ValueError):
        return {}
    unknowns = (dim + 1) * n_nodes
    pairs = ((dim + 1) * nen) ** 2 * n_cells
    kept = n_steps // every + 2
    nonzeros = (dim + 1) ** 2 * element_of(data.get("geometry", {})).stencil * n_nodes
    return {"mesh": 8.0 * (dim * n_nodes + nen * n_cells),
            "assembly": 24.0 * pairs,
            "matrices": BYTES_PER_NONZERO * nonzeros,
            "factors": _factor(unknowns, nonzeros),
            "time levels": 2 * 8.0 * kept * unknowns}


def _factor(unknowns: int, nonzeros: int) -> float:
    """Bytes of one factor of ``unknowns`` unknowns (a matrix of ``nonzeros`` entries), for
    the solver "auto" chooses."""
    from ..solve.linsolve import available_direct
    kind = available_direct(unknowns, nonzeros)
    if kind == "dense":
        return 16.0 * unknowns**2
    return FACTOR_BYTES.get(kind, FACTOR_BYTES["superlu"]) * unknowns * math.log2(max(unknowns, 2))


def total(parts: dict) -> float:
    """The estimated peak (bytes): the mesh and the time levels, and the larger of assembly
    and stepping (the matrices and the factor)."""
    if not parts:
        return 0.0
    stepping = parts["matrices"] + parts["factors"]
    return parts["mesh"] + parts["time levels"] + max(parts["assembly"], stepping)


def check(data: dict, where: str, limit: float | None = None) -> None:
    """Refuse (MemoryError naming the estimate, its largest part and the limit) a scene that
    would need more than ``limit`` bytes (default: the memory available now)."""
    parts = estimate(data)
    if not parts:
        return
    need, limit = total(parts), available() if limit is None else float(limit)
    if need > limit:
        worst = max(parts, key=parts.get)
        raise MemoryError(f"{where}: the scene needs about {need / GIB:.3g} GiB (the largest "
                          f"part, {worst}, {parts[worst] / GIB:.3g} GiB) and the limit is "
                          f"{limit / GIB:.3g} GiB; use a coarser mesh, fewer or thinned time "
                          "levels (output.every), or raise the limit (--memory-limit)")
