"""Reading the validity map (computed by :mod:`hydrolab.verify.validity`, cached in
:mod:`.validity_table`): the linear model's estimated difference from rung 1 of the model
ladder for a scene's linearisation measures."""
from __future__ import annotations

import numpy as np


def _read(points: list[dict], key: str, value: float) -> float:
    """The point's difference interpolated (log-log) at ``value`` of measure ``key``,
    extrapolated linearly in the measure below the first point, held above the last."""
    xs = np.array([p[key] for p in points])
    ds = np.array([max(p["c"], p["u"]) for p in points])
    if value <= 0:
        return 0.0
    if value < xs[0]:
        return float(ds[0] * value / xs[0])
    return float(np.exp(np.interp(np.log(value), np.log(xs), np.log(ds))))


def estimate(c_ratio: float, ev: float, ev_chemical: float = 0.0, dim: int = 2,
             table: dict | None = None) -> tuple[float, str]:
    """The linear model's estimated difference from rung 1 for a scene with measures
    max|c|/c0 = ``c_ratio`` and max|ε_v| = ``ev``, of which ``ev_chemical`` is what the
    concentration alone would cause: the largest of the map's families read at the matching
    measure (the swelling families at c_ratio, consolidation at the mechanical part
    ev − ev_chemical; the plate family for 2D scenes only), and the family it came from."""
    if table is None:
        from .validity_table import MAP as table
    reads = {"swelling": _read(table["swelling"], "c_ratio", c_ratio),
             "plate": _read(table["plate"], "c_ratio", c_ratio),
             "consolidation": _read(table["consolidation"], "ev", max(ev - ev_chemical, 0.0))}
    if dim == 1:
        del reads["plate"]
    family = max(reads, key=reads.get)
    return reads[family], family
