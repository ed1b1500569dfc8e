"""Where two features meet, the combination is either verified or refused before any work,
with a message naming both parts."""
from pathlib import Path

import pytest

from hydrolab import Material
from hydrolab.fem.elements import get
from hydrolab.io.scene import Scene
from hydrolab.mesh import line
from hydrolab.problem import Problem

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("plane", ["axisymmetric", "stress", "strain"])
def test_a_plane_on_a_line_mesh_is_refused_not_dropped(plane):
    with pytest.raises(ValueError, match=rf"plane = '{plane}' is out of range for a 1D mesh"):
        Problem(line(1e-3, 4), get("line2"), Material(), plane=plane)


def test_a_plane_in_a_1d_scene_is_refused_not_dropped(tmp_path):
    scene = ROOT / "scenes" / "example2_reduced_1d.toml"
    text = scene.read_text().replace("[material]\n", '[material]\nplane = "axisymmetric"\n', 1)
    path = tmp_path / "s.toml"
    path.write_text(text)
    with pytest.raises(ValueError, match=r"material: plane = 'axisymmetric' is out of range for a 1D geometry"):
        Scene.from_toml(path)
