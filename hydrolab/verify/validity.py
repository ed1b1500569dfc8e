"""Where the linear model holds: its difference from rung 1 of the model ladder over loads.

Three families of scenes, each run with the linear model and with rung 1 (full Newton) on the
same mesh and time grid (lumped capacity, backward Euler on a geometric grid to 2 L²/D):

* ``swelling``: the 1D layer (1 mm, 32 cells) swelling to c_b at its free end, load c_b/c0;
* ``consolidation``: the same layer drained (c = 0) under a sudden compressive traction
  −s E at t = 0+, load s (traction / E);
* ``plate``: a quarter of a free square plate (1 mm, 8 × 8 Q4, plane strain; rollers on the
  two symmetry edges) swelling to c_b on its two outer edges, load c_b/c0.

Every family also runs rung 2 (finite strain; the plate in plane strain).  The plate at rung
2 has no free-swelling equilibrium above RT c_b ≈ μ (c_b/c0 ≈ 1.25 with Table 1: the
biaxial Cauchy stress of the neo-Hookean solid is bounded by μ): its points past that measure
a plate still swelling at 2 L²/D, and where the bath's edge itself has no equilibrium at the
start, the point has no rung-2 keys (the map holds rung 2's last value above it).

The *difference* of a field is max_t,x |f₁ − f_lin| / max_t,x |f_lin|; a point's difference is
the larger of those of u and c.  Each point also records the linearisation measures of the
linear run, max|c|/c0 and max|ε_v| (at the quadrature points), by which a scene's own
measures are read against the map (:func:`estimate`).

``python -m hydrolab.verify.validity`` recomputes the map and writes
``hydrolab/post/validity_table.py`` (a cache; ``tests/test_validity.py`` recomputes points
of it).
"""
from __future__ import annotations

import dataclasses
import warnings
from pathlib import Path

import numpy as np

from ..fem.elements import get
from ..mesh import rectangle
from ..model import Material
from ..problem import Dirichlet, Problem, layer, step
from ..io.linearisation import Tracker
from ..solve import MonotonicityWarning, NewtonError, integrate
from ..errors import InputError

LENGTH = 1e-3                                 # m
LEVELS = (0.01, 0.05, 0.20)
LOADS = {"swelling": tuple(np.geomspace(0.01, 3.0, 9)),
         "consolidation": tuple(np.geomspace(0.003, 0.3, 7)),
         "plate": tuple(np.geomspace(0.01, 3.0, 9))}
TABLE = Path(__file__).resolve().parent.parent / "post" / "validity_table.py"


def scene(family: str, load: float, material: Material | None = None) -> Problem:
    """The linear problem of ``family`` at ``load`` (c_b/c0 or traction/E)."""
    m = material or Material()
    if family == "swelling":
        return layer(m, LENGTH, 32, c_b=load * m.c0)
    if family == "consolidation":
        return layer(m, LENGTH, 32, c_b=0.0, traction=step(-load * m.E))
    if family == "plate":
        cb = load * m.c0
        return Problem(rectangle(LENGTH, LENGTH, 8, 8, "q4"), get("q4", dim=2), m,
                       dirichlet=(Dirichlet("ux", "left", 0.0), Dirichlet("uy", "bottom", 0.0),
                                  Dirichlet("c", "right", cb), Dirichlet("c", "top", cb)))
    raise InputError(f"family = {family!r} is out of range: allowed one of {sorted(LOADS)}")


def times(material: Material | None = None) -> np.ndarray:
    """0, then 40 steps geometric from 1e-3 to 2 L²/D (s)."""
    tau = LENGTH**2 / (material or Material()).D
    return np.concatenate([[0.0], np.geomspace(1e-3 * tau, 2 * tau, 40)])


def difference(problem, grid) -> dict:
    """Run ``problem`` with the linear model, rung 1 and rung 2 (not in plane stress, where it
    is refused); the differences of c and
    u, linear against rung 1 (``c``, ``u``), against rung 2 (``c2``, ``u2``) and rung 1 against
    rung 2 (``c12``, ``u12``), each relative to the first model's largest value, and the
    linear run's measures; without rung 2's keys where rung 2 finds no equilibrium (a free
    plate in plane strain above RT c_b ≈ μ)."""
    models = ("linear", "log-small-strain") + (() if problem.case.plane_stress else ("finite-strain",))
    runs = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MonotonicityWarning)      # lumped: it does not fire
        for model in models:
            p = dataclasses.replace(problem, model=model)
            try:
                runs[model] = [s for _, s in integrate(p, grid, capacity="lumped")]
            except NewtonError:                 # rung 2 without an equilibrium: no point
                if model != "finite-strain":
                    raise

    def rel(first, second, f):
        a_, b_ = runs[first], runs[second]
        return (max(np.abs(f(a) - f(b)).max() for a, b in zip(a_, b_))
                / max(max(np.abs(f(a)).max() for a in a_), 1e-300))
    pairs = {"": ("linear", "log-small-strain"), "2": ("linear", "finite-strain"),
             "12": ("log-small-strain", "finite-strain")}
    out = {}
    for suffix, (first, second) in pairs.items():
        if second in runs:
            out[f"c{suffix}"] = rel(first, second, lambda s: s.c)
            out[f"u{suffix}"] = rel(first, second, lambda s: s.u)
    tracker = Tracker(problem)
    for s in runs["linear"]:
        tracker.see(s.y)
    return dict(out, c_ratio=tracker.c_max / problem.material.c0, ev=tracker.ev_max)


def sweep(family: str, loads=None) -> list[dict]:
    """One :func:`difference` per load of ``family`` (default :data:`LOADS`)."""
    grid = times()
    return [dict(load=float(x), **difference(scene(family, x), grid)) for x in (loads or LOADS[family])]


def crossing(loads, diffs, level: float) -> float | None:
    """The load at which ``diffs`` first reaches ``level`` (log-log interpolation), or None."""
    x, d = np.log(np.asarray(loads, float)), np.log(np.maximum(np.asarray(diffs, float), 1e-300))
    above = np.nonzero(d >= np.log(level))[0]
    if above.size == 0:
        return None
    k = above[0]
    if k == 0:
        return float(np.exp(x[0]))
    f = (np.log(level) - d[k - 1]) / (d[k] - d[k - 1])
    return float(np.exp(x[k - 1] + f * (x[k] - x[k - 1])))


def write(path: Path = TABLE) -> Path:
    """Recompute the map and write it as a Python module (atomically)."""
    table = {family: sweep(family) for family in LOADS}
    lines = ['"""The validity map, written by ``python -m hydrolab.verify.validity``. Do not edit.',
             "", "Per family, the points of :func:`hydrolab.verify.validity.sweep`.", '"""', "", "MAP = {"]
    for family, points in table.items():
        lines.append(f"    {family!r}: [")
        lines += [f"        {{{', '.join(f'{k!r}: {float(v)!r}' for k, v in p.items())}}}," for p in points]
        lines.append("    ],")
    lines.append("}")
    tmp = path.with_suffix(".tmp")
    tmp.write_text("\n".join(lines) + "\n")
    tmp.replace(path)
    return path


if __name__ == "__main__":
    print(f"wrote {write()}")
