"""The public API: ``import hydrolab as hl`` and the README's Mandel block, run as written,
against the shipped scene it restates."""
import re
from pathlib import Path

import numpy as np
import pytest

import hydrolab as hl
from hydrolab.errors import InputError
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
    calls = len(re.findall(r"\b\w+\s*\(", re.sub(r"#.*", "", block)))    # every call, any name
    assert calls <= 4
    assert f"That is {['zero', 'one', 'two', 'three', 'four'][calls]} calls" in " ".join(readme.split())


def test_the_namespace_gives_a_run_and_infers_the_element():
    p = hl.Problem(hl.line(1e-3, 4), dirichlet=(hl.Dirichlet("u", "left", 0.0),) + hl.drained("right", value=1.0))
    assert p.element.name == "line2" and p.material == hl.Material()
    (_, s0), (_, s1) = list(hl.integrate(p, [0.0, 100.0]))
    assert s1.plate.size == 0 and s1.c.shape == (5,)
    assert set(hl.__all__) <= set(dir(hl))


def test_the_shorthands_are_the_long_forms():
    """rollers=, drained= and a plates mapping build the conditions the long forms build, and
    a side that is not normal to an axis, or unknown, is refused by name."""
    mesh = hl.rectangle(1e-3, 0.25e-3, 4, 2)
    short = hl.Problem(mesh, rollers=("left", "bottom"), drained="right",
                       plates={"top": hl.step(-10.0)})
    long = hl.Problem(mesh, dirichlet=hl.rollers("left", "bottom") + hl.drained("right"),
                      plates=[hl.plate("top", "uy", hl.step(-10.0))])
    assert short.dirichlet == long.dirichlet and short.plates == long.plates
    one_d = hl.Problem(hl.line(1e-3, 4), rollers="left", drained=["right"])
    assert [(d.field, d.boundary) for d in one_d.dirichlet] == [("u", "left"), ("c", "right")]
    with pytest.raises(InputError, match="rollers: side 'lft' is out of range"):
        hl.Problem(mesh, rollers="lft", drained="right")
    disc = hl.quarter_disc(1e-3, 2)
    with pytest.raises(InputError, match="plates: side 'surface' is not a straight side"):
        hl.Problem(disc, plates={"surface": hl.step(-1.0)})


def test_integrate_takes_the_grid_or_the_times_not_both():
    p = hl.Problem(hl.line(1e-3, 4), rollers="left", drained="right")
    uniform = [t for t, _ in hl.integrate(p, t_end=10.0, n_steps=2)]
    geometric = [t for t, _ in hl.integrate(p, t_end=100.0, n_steps=2, first_step=1.0)]
    assert uniform == [0.0, 5.0, 10.0] and np.allclose(geometric, [0.0, 1.0, 100.0])
    with pytest.raises(InputError, match="both given"):
        next(hl.integrate(p, [0.0, 1.0], t_end=1.0))
    with pytest.raises(InputError, match="t_end and n_steps"):
        next(hl.integrate(p, t_end=1.0))
    with pytest.raises(InputError, match="n_steps = 0 is out of range"):
        next(hl.integrate(p, t_end=1.0, n_steps=0))
