"""Animations are written whole, one frame per kept time level."""
import copy

import numpy as np
from matplotlib.animation import AbstractMovieWriter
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


class Recorder(AbstractMovieWriter):
    """A movie writer that keeps, at each grabbed frame, what the colour mesh shows: the cells'
    colour values, their corners (mm) and the title."""

    def setup(self, fig, outfile, dpi=None):
        from matplotlib.collections import PolyCollection
        super().setup(fig, outfile, dpi)
        self.mesh = next(c for c in fig.axes[0].collections
                         if isinstance(c, PolyCollection) and c.get_array() is not None)
        self.frames = []

    def grab_frame(self, **savefig_kwargs):
        self.fig.canvas.draw()
        corners = [p.vertices[:-1] for p in self.mesh.get_paths()]         # closed polygons
        self.frames.append((np.array(self.mesh.get_array()), np.array(corners),
                            self.fig.axes[0].get_title()))

    def finish(self):
        pass


def test_swelling_front_colours_each_cell_by_its_mean_c_on_the_deformed_mesh(tmp_path):
    from hydrolab.course.animate import MAX_FRAMES, swelling_front
    r = short("example1_free_swelling", 7)
    scale, c0 = 3.0, 159.0
    anim = swelling_front(r, scale=scale, c0=c0)
    rec = Recorder()
    anim.save(tmp_path / "unused.gif", writer=rec)
    assert len(rec.frames) == r.times.size <= MAX_FRAMES
    for k, (colours, corners, title) in enumerate(rec.frames):
        mean_c = np.array([np.mean([r.c[k][n] for n in cell]) for cell in r.cells]) + c0
        assert np.allclose(colours, mean_c, rtol=0, atol=1e-9), k
        moved = (r.nodes + scale * r.u[k]) * 1e3
        assert np.allclose(corners, moved[r.cells[:, :4]], rtol=0, atol=1e-9), k
        assert title.startswith(f"t = {r.times[k]:,.0f} s,") and "× 3" in title
    assert rec.frames[-1][0].max() > rec.frames[0][0].max()                 # the ions came in
    fig = rec.fig
    bar = next(a for a in fig.axes if a is not fig.axes[0])
    assert "mol/m³" in bar.get_ylabel()
    lo, hi = rec.mesh.get_clim()                                             # fixed over the run
    assert np.isclose(lo, r.c[:, r.cells].mean(axis=-1).min() + c0)
    assert np.isclose(hi, r.c[:, r.cells].mean(axis=-1).max() + c0)


def test_a_long_run_is_shown_in_at_most_sixteen_frames_first_and_last_kept():
    from hydrolab.course.animate import frame_levels
    assert frame_levels(7).tolist() == list(range(7))
    levels = frame_levels(41)
    assert levels.size == 16 and levels[0] == 0 and levels[-1] == 40 and (np.diff(levels) > 0).all()


def test_the_player_asks_nothing_off_the_page():
    from hydrolab.course.animate import jshtml, swelling_front
    r = short("example1_free_swelling", 3)
    html = jshtml(swelling_front(r, dpi=100))
    assert "http" not in html and "<link" not in html and 'class="fa' not in html
    assert html.count("data:image/png;base64") == r.times.size
    assert "▶" in html and html.count("<button") == 9


def test_a_front_of_a_line_is_refused_by_name():
    import pytest
    from hydrolab.course.animate import swelling_front
    from hydrolab.errors import InputError
    with pytest.raises(InputError, match="nodes of dim = 1 are out of range for a swelling front"):
        swelling_front(short("example2_reduced_1d", 2))
