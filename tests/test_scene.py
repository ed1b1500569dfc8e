"""Scenes are validated on load: unknown keys, missing fields and out-of-range values are
errors that name them; nothing is evaluated as code."""
import copy
import tomllib
from pathlib import Path

import numpy as np
import pytest

from hydrolab.io import Scene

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


def layer_scene(n_el=16, **material):
    """A 1D layer under a boundary concentration, every material constant given in SI."""
    return {"name": "layer", "geometry": {"kind": "line", "length": 1e-3, "n_el": n_el, "element": "line3"},
            "material": {"E": 2.0e6, "nu": 0.2, "D": 1.0e-9, "c0": 100.0, "T": 310.0, **material},
            "dirichlet": [{"field": "u", "boundary": "left", "value": 0.0},
                          {"field": "c", "boundary": "right", "value": 10.0}],
            "traction": [{"boundary": "right", "value": 0.0}],
            "time": {"t_end": 150.0, "n_steps": 60, "capacity": "lumped", "grid": "geometric", "first_step": 0.01,
                     "scheme": "bdf2"}}


def test_a_scene_means_what_its_si_values_say():
    """The scene's run against the exact series for the same constants (not Table 1's): the
    relative L2 error of c at t_end falls at BDF2's second order when the steps are refined
    four times, to well below 1 % (the spatial error of 8 quadratic elements is ~1e-4)."""
    from hydrolab import Material
    from hydrolab.verify import analytic
    from hydrolab.post import l2_error, l2_norm
    from hydrolab.io import run
    m = Material(E=2.0e6, nu=0.2, D=1.0e-9, c0=100.0, T=310.0)
    errors = []
    for n_steps in (60, 240):
        d = layer_scene(8)
        d["time"]["n_steps"] = n_steps
        scene = Scene(d)
        r = run(scene)
        assert r.times[-1] == 150.0 and np.isclose(r.times[1], 0.01, rtol=1e-12)
        p = scene.problem
        exact = lambda x: analytic.concentration_load(np.ravel(x), [150.0], m, 1e-3, 10.0)[0].reshape(np.shape(x))
        errors.append(l2_error(p, r.c[-1], exact) / l2_norm(p, exact))
    # four times the steps: 16x for second order; at least 8x (order ≥ 1.5) allowed
    assert errors[1] < errors[0] / 8 and errors[1] < 1e-3


def test_ramps_in_scenes_start_and_last_as_written():
    d = layer_scene()
    d["traction"][0]["value"] = {"kind": "ramp", "value": -4e3, "duration": 20.0, "start": 10.0}
    load = Scene(d).problem.tractions[0].value
    assert [load(t) for t in (0.0, 10.0, 20.0, 30.0, 100.0)] == [0.0, 0.0, -2e3, -4e3, -4e3]
