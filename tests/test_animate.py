"""Animations are written whole, one frame per kept time level."""
import copy

import numpy as np
from PIL import Image

from hydrolab.course.animate import concentration_front, swelling, writer_for
from hydrolab.course.examples import load
from hydrolab.io import run
from hydrolab.io import Scene


def short(name, n_steps):
    s = load(name)
    d = copy.deepcopy(s.data)
    d["time"].update(n_steps=n_steps, hold_steps=min(d["time"].get("hold_steps", 0), n_steps - 1))
    return run(Scene(d, name))


def frames(path):
    with Image.open(path) as im:
        return im.n_frames, im.size


def test_concentration_front_gif(tmp_path):
    r = short("example2_reduced_1d", 8)
    path = concentration_front(r, tmp_path / "front.mp4", c0=159.0)
    assert path.suffix in (".gif", ".mp4") and path.exists()
    if path.suffix == ".gif":
        n, size = frames(path)
        assert n == r.times.size and size[0] > 100
    assert [p.name for p in tmp_path.iterdir()] == [path.name]      # no temporary left


def test_swelling_gif(tmp_path):
    r = short("example1_free_swelling", 7)
    path = swelling(r, tmp_path / "swelling.gif")
    n, _ = frames(path)
    assert n == r.times.size


def test_writer_falls_back_to_gif(tmp_path):
    name, path = writer_for(tmp_path / "a.gif")
    assert (name, path.suffix) == ("pillow", ".gif")
