"""A configuration as a scene's tables (what a sweep runs): the same bar or square, loads and
time grid as :mod:`hydrolab.verify.pairs.scenario`, written in the scene file's words, with
two probes.  A value a scene cannot say is written as the key a user would try (so the scene
reader refuses it, naming the key)."""
from __future__ import annotations

import numpy as np

from .scenario import A, FINAL, H_MEMBRANE, INITIAL_C, T_LOAD, area, steps, t_end

SOURCE = "sweep.toml"


def _history(kind: str, value: float):
    return {"constant": value,
            "ramp": {"kind": "ramp", "value": value, "duration": T_LOAD},
            "step": {"kind": "step", "value": value, "start": T_LOAD / 2},
            "staircase": {"kind": "staircase", "increment": value / 2, "interval": T_LOAD / 2,
                          "count": 2},
            "table": {"kind": "table", "times": [0.0, T_LOAD / 2, T_LOAD],
                      "values": [0.0, value / 3, value]},
            "field": {"kind": "field", "value": value}}[kind]


def probe_points(geometry: str) -> np.ndarray:
    """The two probes (2, dim) in m."""
    return np.array([[0.37 * A], [0.81 * A]]) if geometry == "1d" else \
        np.array([[0.29 * A, 0.63 * A], [0.84 * A, 0.21 * A]])


def scene_of(config: dict) -> dict:
    """The scene's tables of ``config``."""
    one = config["geometry"] == "1d"
    far, normal = ("right", "u") if one else ("top", "uy")
    load = config["load"]
    value = _history(config["time"], FINAL[load] * (area(config["geometry"]) if load == "plate" else 1.0))
    geometry = {"kind": "line", "length": A, "n_el": 3, "element": config["element"]} if one else \
        {"kind": "rectangle", "lx": A, "ly": A, "nx": 2, "ny": 2, "element": config["element"]}
    data = {"name": "pair", "geometry": geometry,
            "material": {} if one else {"plane": config["geometry"]}, "model": config["model"]}
    rollers = [{"field": "u", "boundary": "left", "value": 0.0}] if one else \
        [{"field": "ux", "boundary": "left", "value": 0.0}, {"field": "uy", "boundary": "bottom", "value": 0.0}]
    drained = [] if load in ("c", "flux", "membrane") else [{"field": "c", "boundary": far, "value": 0.0}]
    data["dirichlet"] = rollers + drained + (
        [{"field": "c" if load == "c" else normal, "boundary": far, "value": value}] if load in ("c", "u") else [])
    if load == "traction":
        data["traction"] = [{"boundary": far, "value": value} if one else {"boundary": far, "ty": value}]
    elif load in ("pressure", "flux"):
        data[load] = [{"boundary": far, "value": value}]
    elif load == "plate":
        data["plate"] = [{"boundary": far, "field": normal, "force": value}]
    elif load == "membrane":
        data["membrane"] = [{"boundary": far, "h": H_MEMBRANE, "c_bath": value}]
    time = {"t_end": t_end(config["scheme"]), "n_steps": steps(config["scheme"]), "scheme": config["scheme"],
            "capacity": config["capacity"], "jump": config["start"]}
    if config["scheme"] == "theta":
        time["theta"] = 0.75
    if config["scheme"] == "startup":
        time.update(scheme="crank-nicolson", startup=2)
    if config["solver"] != "auto":
        time["solver"] = config["solver"]
    data["time"] = time
    if config.get("initial", "drained") == "undrained":
        data["initial"] = {"c": INITIAL_C, "equilibrium": "undrained"}
    data["probe"] = [dict(zip(("x", "y"), map(float, p)), name=f"p{k}")
                     for k, p in enumerate(probe_points(config["geometry"]))]
    return data


__all__ = ["SOURCE", "probe_points", "scene_of"]
