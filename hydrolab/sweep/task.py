"""One point of a sweep, run where a worker runs it: the scene with the point's values set,
integrated, and what the outputs keep of it.  Pure: the same point gives the same bits on
any worker, or in the client itself (no Dask here)."""
from __future__ import annotations

import time
import traceback

import numpy as np

from ..io.scene import Scene
from ..solve.newton import NewtonError
from ..verify.gallery import benchmarks, terzaghi
from ..verify.gallery.measure import histories, peak
from .spec import Output, with_point
from ..errors import InputError

#: what a failed run is recorded with (a run that raises anything else is a bug, and raises)
FAILURES = (InputError, NewtonError, FloatingPointError, np.linalg.LinAlgError)


def scene_of(scene: dict, source: str, point: tuple) -> Scene:
    """The scene ``scene`` (its tables) with ``point`` ((path, value), ...) set."""
    return Scene(with_point(scene, point), source)


def _errors(case: str, sc, run: dict) -> tuple[float, float]:
    if case in benchmarks.CASES:
        e = benchmarks.measured(sc, run)
        return e["c"], e.get("plate", np.nan)
    if case in terzaghi.CASES:
        e = terzaghi.measured(sc, run)
        return e["c"], e["u"]
    raise InputError(f"output error: case = {case!r} is out of range: allowed one of "
                     f"{benchmarks.CASES + terzaghi.CASES}")


def outputs_of(outputs: tuple[Output, ...], sc, run: dict) -> dict:
    """{variable: value} of one run: histories (nt,), the rest numbers."""
    out = {}
    for o in outputs:
        if o.kind == "error":
            out["error_c"], out["error_plate"] = _errors(o.case, sc, run)
            continue
        values = run[f"{o.field}:{o.probe}"]
        if o.kind == "history":
            out[o.names()[0]] = values
        elif o.kind == "final":
            out[o.names()[0]] = float(values[-1])
        elif o.kind == "settle":
            out[o.names()[0]] = settle_time(run["t"], values, o.fraction)
        else:
            out[o.names()[0]], out[o.names()[1]] = peak(run["t"], values)
    return out


def settle_time(t: np.ndarray, values: np.ndarray, fraction: float) -> float:
    """The first time (s) after which the history stays past ``fraction`` of its way from
    its first value to its last, interpolated linearly in log t; NaN if it never moves.

    >>> round(settle_time(np.array([0.0, 1.0, 10.0, 100.0]), np.array([0.0, 0.5, 0.95, 1.0]), 0.9), 3)
    7.743
    """
    way = (values - values[0]) / (values[-1] - values[0]) if values[-1] != values[0] else None
    if way is None:
        return float("nan")
    below = np.flatnonzero(way < fraction)
    k = int(below[-1]) if below.size else 0
    if k + 1 >= t.size or t[k] <= 0:
        return float(t[min(k + 1, t.size - 1)])
    w = (fraction - way[k]) / (way[k + 1] - way[k])
    return float(np.exp(np.log(t[k]) + w * (np.log(t[k + 1]) - np.log(t[k]))))


def run_point(scene: dict, source: str, point: tuple, outputs: tuple) -> dict:
    """Run one point: {"status": "ok" or "failed", "message", "wall" (s), "values"}; a run
    refused or failing as :data:`FAILURES` is recorded, not raised."""
    start = time.perf_counter()
    try:
        sc = scene_of(scene, source, point)
        run = histories(sc)
        values = outputs_of(outputs, sc, run)
    except FAILURES as err:
        last = traceback.extract_tb(err.__traceback__)[-1]
        return {"status": "failed", "message": f"{type(err).__name__}: {err} ({last.name})",
                "wall": time.perf_counter() - start, "values": {}}
    return {"status": "ok", "message": "", "wall": time.perf_counter() - start, "values": values}


def run_batch(scene: dict, source: str, batch: list, outputs: tuple) -> list:
    """[(index, result), ...] of ``batch`` [(index, point), ...], run one after another (a
    task of several small runs, so that the engine's overhead is paid once)."""
    return [(index, run_point(scene, source, point, outputs)) for index, point in batch]


__all__ = ["FAILURES", "outputs_of", "run_batch", "run_point", "scene_of"]
