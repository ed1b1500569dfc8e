"""Scenes are validated on load: unknown keys, missing fields and out-of-range values are
errors that name them; nothing is evaluated as code."""
import copy
import tomllib
from pathlib import Path

import numpy as np
import pytest

from hydrolab.scene import Scene

SCENES = Path(__file__).resolve().parent.parent / "scenes"


def base():
    with (SCENES / "example3_traction.toml").open("rb") as f:
        return tomllib.load(f)


@pytest.mark.parametrize("path", sorted(SCENES.glob("*.toml")), ids=lambda p: p.stem)
def test_every_shipped_scene_loads(path):
    s = Scene.from_toml(path)
    t = s.times()
    assert t[0] == 0 and np.all(np.diff(t) > 0) and t[-1] == s.data["time"]["t_end"]
    assert t.size == s.data["time"]["n_steps"] + 1


@pytest.mark.parametrize("edit, message", [
    (lambda d: d.update(colour="red"), r"unknown key\(s\) \['colour'\]"),
    (lambda d: d["geometry"].update(lz=1.0), r"geometry: unknown key\(s\) \['lz'\]"),
    (lambda d: d.pop("time"), r"missing key\(s\) \['time'\]"),
    (lambda d: d["geometry"].pop("nx"), r"geometry: missing key\(s\) \['nx'\]"),
    (lambda d: d["geometry"].update(nx=0), r"geometry.nx: 0 is out of range"),
    (lambda d: d["material"].update(nu=0.5), r"material: nu = 0.5 is out of range"),
    (lambda d: d["material"].update(plane="shell"), r"material.plane: 'shell' is out of range"),
    (lambda d: d["time"].update(scheme="rk4"), r"time.scheme: 'rk4' is out of range"),
    (lambda d: d["time"].update(t_end=-1.0), r"time.t_end: -1.0 is out of range"),
    (lambda d: d["dirichlet"][0].update(field="p"), r"dirichlet\[0\].field: 'p' is out of range"),
    (lambda d: d["dirichlet"][0].update(value={"kind": "exec", "code": "1"}),
     r"dirichlet\[0\].value: .* allowed a number or a table with kind"),
    (lambda d: d["dirichlet"][0].update(value="__import__('os')"),
     r"dirichlet\[0\].value: .* allowed a number"),
    (lambda d: d["dirichlet"][0].update(boundary="middle"), r"boundary = 'middle' is out of range"),
    (lambda d: d["traction"][0].update(ty={"kind": "ramp", "value": 1.0}),
     r"traction\[0\].ty: missing key\(s\) \['duration'\]"),
    (lambda d: d["probe"][0].update(x=1.0), r"points\[0\] = \[1.0, 0.0035\] is out of range"),
])
def test_bad_scene_is_refused_by_name(edit, message):
    d = copy.deepcopy(base())
    edit(d)
    with pytest.raises(ValueError, match=message):
        Scene(d, "scene")


def test_printed_convention_past_its_bound_is_refused_on_load():
    d = copy.deepcopy(base())
    d["material"].update(convention="printed", c0=300.0)
    with pytest.raises(ValueError, match="ill-posed"):
        Scene(d, "scene")
