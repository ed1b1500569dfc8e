"""A sweep's size before anything is made: its points, the time of all of them (the mean of
:func:`hydrolab.io.workload.seconds` over up to :data:`SAMPLE` points, evenly spread, times
their number) and the memory of its store, whose dataset is made in full before the first run
(:mod:`hydrolab.sweep.store`)."""
from __future__ import annotations

import math

import numpy as np

from ..io import memory, workload
from .spec import with_point
from .store import MESSAGE

#: the points of a sweep whose estimates are averaged
SAMPLE = 64


def _sample(sweep) -> list[dict]:
    """The scene tables of up to :data:`SAMPLE` of the sweep's points, evenly spread in C
    order (the points are never all listed: a sweep may have millions)."""
    shape = sweep.shape()
    flat = np.linspace(0, math.prod(shape) - 1, min(SAMPLE, math.prod(shape)))
    return [with_point(sweep.scene, sweep.point(np.unravel_index(f, shape)))
            for f in np.unique(flat.round().astype(np.int64))]


def store_bytes(sweep, levels: int) -> float:
    """Bytes of the sweep store's dataset built in full (status, session, time, message and
    every output; histories ``levels`` long), twice: the arrays and Zarr's encoded copy."""
    points = math.prod(sweep.shape())
    per_point = 1 + 4 + 8 + 4 * MESSAGE
    for o in sweep.outputs:
        per_point += 8 * len(o.names()) * (levels if o.kind == "history" else 1)
    return 2.0 * points * per_point


def sweep_summary(sweep) -> tuple[str, float, float]:
    """The line printed before a sweep, its estimated seconds (all points, one core) and the
    store's bytes."""
    points = math.prod(sweep.shape())
    sample = _sample(sweep)
    s = points * float(np.mean([workload.seconds(d) for d in sample]))
    levels = max(workload.count(d)[0] for d in sample) + 1
    need = store_bytes(sweep, levels)
    return (f"{sweep.source}: {points} points, estimated {workload.duration(s)} of one core in all "
            f"and {need / memory.GIB:.2g} GiB for its store"), s, need


def check_store_memory(sweep, need: float) -> None:
    """Refuse (MemoryError naming both numbers) a store larger than the memory available."""
    free = memory.available()
    if need > free:
        raise MemoryError(f"{sweep.source}: the store of {math.prod(sweep.shape())} points "
                          f"needs about {need / memory.GIB:.3g} GiB and {free / memory.GIB:.3g} "
                          "GiB are available; sweep fewer points (or split the sweep)")
