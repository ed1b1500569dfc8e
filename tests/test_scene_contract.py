"""What a scene file means, checked through the scene file itself (not the Python API):
a ``[[flux]]`` value is the outward flux J·n, and the time grid ends at ``t_end`` after
``n_steps`` steps, uniform or geometric."""
import tomllib

import numpy as np
import pytest

from hydrolab.io import Scene, run
from hydrolab.post import ion_content

Q = 2e-5          # mol/(m² s), outward
T_END = 500.0     # s: the layer loses Q T = 1e-2 mol/m², 10 mol/m³ on average

LAYER = f"""
name = "flux_out"

[geometry]
kind = "line"
length = 1e-3
n_el = 8
element = "line2"

[material]
convention = "swelling"

[[dirichlet]]
field = "u"
boundary = "left"
value = 0.0

[[flux]]
boundary = "right"
value = {Q}

[time]
t_end = {T_END}
n_steps = 10
scheme = "backward-euler"
capacity = "lumped"

[[probe]]
name = "top"
x = 1e-3
"""


def _scene(text: str, **time) -> Scene:
    data = tomllib.loads(text)
    data["time"].update(time)
    return Scene(data, "flux_out.toml")


def test_an_outward_flux_in_a_scene_empties_the_layer_at_its_rate():
    """Closed but for the flux: the content ∫ (c + c0 ε_v) falls by exactly Q t (mol/m²),
    whatever the mesh and steps (each step conserves it to round-off)."""
    scene = _scene(LAYER)
    r = run(scene)
    content = np.array([ion_content(scene.problem, u, c) for u, c in zip(r.u, r.c)])
    assert np.allclose(content - content[0], -Q * r.times, rtol=0, atol=1e-9 * Q * T_END)
    assert r.probe("top")[-1] < 0                              # ions left: c fell


@pytest.mark.parametrize("grid", [{}, {"grid": "geometric", "first_step": 5.0},
                                  {"grid": "geometric", "first_step": 5.0, "hold_steps": 3}])
def test_a_scenes_time_grid_ends_at_t_end_after_n_steps(grid):
    scene = _scene(LAYER, **grid)
    t = scene.times()
    assert t.size == 11 and t[0] == 0.0 and t[-1] == T_END and np.all(np.diff(t) > 0)
    r = run(scene)
    assert r.times.size == 11 and r.times[-1] == T_END           # the run reaches it too
