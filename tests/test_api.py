"""The public API: ``import hydrolab as hl`` and the README's Mandel block, run as written,
against the shipped scene it restates."""
import re
from pathlib import Path

import numpy as np

import hydrolab as hl
from hydrolab.io.scene import Scene
from hydrolab.verify.gallery.measure import histories

ROOT = Path(__file__).resolve().parents[1]


def test_the_readme_mandel_block_is_the_gallery_scene():
    readme = (ROOT / "README.md").read_text()
    block = re.search(r"\*\*From Python\.\*\*.*?```python\n(.*?)```", readme, re.S).group(1)
    settlements = []
    code = block.replace("    settlement = state.plate[0]",
                         "    settlement = state.plate[0]; settlements.append(settlement)")
    exec(compile(code, "README.md", "exec"), {"settlements": settlements})
    sc = Scene.from_toml(ROOT / "scenes" / "gallery_mandel.toml")
    expected = histories(sc)["plate"]
    assert len(settlements) == expected.size
    assert np.abs(np.array(settlements) - expected).max() <= 1e-12 * np.abs(expected).max()
    calls = len(re.findall(r"\bhl\.\w+\(", block))
    assert f"That is {['zero', 'one', 'two', 'three', 'four', 'five', 'six', 'seven', 'eight', 'nine'][calls]} calls" in " ".join(readme.split())


def test_the_namespace_gives_a_run_and_infers_the_element():
    p = hl.Problem(hl.line(1e-3, 4), dirichlet=(hl.Dirichlet("u", "left", 0.0),) + hl.drained("right", value=1.0))
    assert p.element.name == "line2" and p.material == hl.Material()
    (_, s0), (_, s1) = list(hl.integrate(p, [0.0, 100.0]))
    assert s1.plate.size == 0 and s1.c.shape == (5,)
    assert set(hl.__all__) <= set(dir(hl))
