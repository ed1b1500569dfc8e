"""What the gallery measures: histories against a series, the peak of an overshoot, and a
case's scene at another resolution."""
from __future__ import annotations

import copy
import tomllib
import warnings

import numpy as np

from ...io.scene import SCENES, Scene
from ...post.plates import plate_displacements
from ...post.probes import evaluate, weights
from ...problem import assemble_system
from ...solve import MonotonicityWarning, integrate

#: the scenes of the gallery, ``scenes/gallery_<case>.toml`` in the repository


def scene(case: str, geometry: dict | None = None, time: dict | None = None,
          convention: str | None = None) -> Scene:
    """The gallery scene of ``case`` with entries of its ``[geometry]`` and ``[time]`` tables
    replaced (a resolution study) and, if given, another convention."""
    with (SCENES / f"gallery_{case}.toml").open("rb") as f:
        data = tomllib.load(f)
    data = copy.deepcopy(data)
    data["geometry"].update(geometry or {})
    data["time"].update(time or {})
    if convention is not None:
        data["material"]["convention"] = convention
    return Scene(data, f"gallery_{case}")


def histories(sc: Scene) -> dict:
    """Run ``sc``: ``t`` (nt,) s; per probe of the scene, ``c:<name>`` (nt,) mol/m³ and
    ``u:<name>`` (nt,) m (its last component: u in 1D, u_y = u_z in 2D); ``plate`` (nt,) m,
    the first plate's displacement (without plates: absent); ``state``, the last State."""
    p = sc.problem
    probes = sc.probes()
    located = weights(p.mesh, p.element, np.array(list(probes.values())).reshape(len(probes), -1))
    system = assemble_system(p, sc.integrator_options()["capacity"])
    rows = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MonotonicityWarning)
        for t, s in integrate(p, sc.times(), **sc.integrator_options()):
            u = evaluate(located, s.u).reshape(len(probes), -1)[:, -1]
            plate = plate_displacements(system, s.u)[:1] if p.plates else np.zeros(0)
            rows.append(np.concatenate([[t], evaluate(located, s.c), u, plate]))
    rows = np.array(rows)
    n = len(probes)
    out = {"t": rows[:, 0], "state": s}
    for k, name in enumerate(probes):
        out[f"c:{name}"], out[f"u:{name}"] = rows[:, 1 + k], rows[:, 1 + n + k]
    if p.plates:
        out["plate"] = rows[:, 1 + 2 * n]
    return out


def relative_max(computed, exact, scale: float, keep=None) -> float:
    """max |computed − exact| / |scale| over the samples where ``keep`` (a mask) holds, all
    by default."""
    diff = np.abs(np.asarray(computed) - np.asarray(exact))
    return float((diff if keep is None else diff[keep]).max() / abs(scale))


def peak(times: np.ndarray, values: np.ndarray) -> tuple[float, float]:
    """(value, time) of the largest sample refined by the parabola through it and its two
    neighbours in log t (the grids are geometric); the sample itself at an end."""
    k = int(np.argmax(values))
    if k == 0 or k == len(values) - 1 or times[k - 1] <= 0:
        return float(values[k]), float(times[k])
    x, y = np.log(times[k - 1:k + 2]), values[k - 1:k + 2]
    a, b, c = np.polyfit(x, y, 2)
    if a >= 0:
        return float(values[k]), float(times[k])
    x_top = -b / (2 * a)
    return float(c - b * b / (4 * a)), float(np.exp(x_top))


__all__ = ["SCENES", "histories", "peak", "relative_max", "scene"]
