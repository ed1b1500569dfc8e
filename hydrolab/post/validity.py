"""Reading the validity map (computed by :mod:`hydrolab.verify.validity`, cached in
:mod:`.validity_table`): the linear model's estimated difference from rung 1 of the model
ladder for a scene's linearisation measures."""
from __future__ import annotations

import numpy as np


#: the difference read for each comparison: its keys in the map's points
PAIRS = {"rung1": ("c", "u"), "rung2": ("c2", "u2"), "rung1-rung2": ("c12", "u12")}


def _read(points: list[dict], key: str, value: float, fields=("c", "u")) -> float:
    """The points' difference (the larger of ``fields``) interpolated (log-log) at ``value``
    of measure ``key``, extrapolated linearly in the measure below the first point, held above
    the last (of the points that have ``fields``)."""
    points = [p for p in points if fields[0] in p]      # rung 2 may lack the last loads
    xs = np.array([p[key] for p in points])
    ds = np.array([max(p[fields[0]], p[fields[1]]) for p in points])
    if value <= 0:
        return 0.0
    if value < xs[0]:
        return float(ds[0] * value / xs[0])
    return float(np.exp(np.interp(np.log(value), np.log(xs), np.log(ds))))


def estimate(c_ratio: float, ev: float, ev_chemical: float = 0.0, dim: int = 2,
             table: dict | None = None, pair: str = "rung1") -> tuple[float, str]:
    """The estimated difference of ``pair`` ("rung1": the linear model against rung 1;
    "rung2": against rung 2; "rung1-rung2": rung 1 against rung 2) for a
    scene with measures max|c|/c0 = ``c_ratio`` and max|ε_v| = ``ev``, of which
    ``ev_chemical`` is what the concentration alone would cause: the largest of the map's
    families read at the matching measure (the swelling families at c_ratio, consolidation
    at the mechanical part ev − ev_chemical; the plate family for 2D scenes only), and the
    family it came from."""
    if table is None:
        from .validity_table import MAP as table
    fields = PAIRS[pair]
    keys = {"swelling": ("c_ratio", c_ratio), "plate": ("c_ratio", c_ratio),
            "consolidation": ("ev", max(ev - ev_chemical, 0.0))}
    if dim == 1:
        del keys["plate"]
    reads = {f: _read(table[f], k, v, fields) for f, (k, v) in keys.items()
             if any(fields[0] in p for p in table[f])}
    family = max(reads, key=reads.get)
    return reads[family], family
