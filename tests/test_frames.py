"""A slider's frames (``hydrolab.course.frames``): drawn in part, each is the figure a full draw
of the same state gives, the kept background is drawn again exactly when what it shows changes,
and an axes keeps its limits only while its data fill them (``frames.rescale``)."""
import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from PIL import Image  # noqa: E402

from hydrolab.course import interactive as ia  # noqa: E402
from hydrolab.course.frames import Frames, fills, rescale  # noqa: E402

#: pixels where a full draw puts a spine or a tick over a curve and a frame the curve over it
#: (module docstring of frames); measured 0 to 0.4 % on these figures
DIFFERING = 0.01
#: levels (of 255) by which a text or legend pasted from its picture may differ from one drawn
#: (two roundings to 8 bits: ``tests/test_sprites.py`` holds the pictures to it)
PASTED = 2


def pixels(png: bytes) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)


def full_draw(fig) -> np.ndarray:
    out = io.BytesIO()
    fig.savefig(out, format="png")
    return pixels(out.getvalue())


def differing(a: np.ndarray, b: np.ndarray) -> float:
    """The share of pixels that differ between two images of one size by more than the
    rounding of a pasted picture (:data:`PASTED`)."""
    assert a.shape == b.shape
    return float(np.mean(np.abs(a - b).max(axis=2) > PASTED))


@pytest.fixture
def figure():
    fig, axes = ia.make_figure()
    yield fig, axes
    plt.close(fig)


MOVES = [{"E": 1.0e6}, {"E": 1.01e6}, {"E": 1.02e6}, {"nu": 0.15}, {"nu": 0.2}]


def test_frames_drawn_in_part_are_the_full_draw(figure):
    """Small moves keep every axes' limits: one background for all frames, each frame the
    full draw of its state, and each move's frame differs from the last (it is not stale)."""
    fig, axes = figure
    frames, values, last = Frames(fig), {}, None
    for move in MOVES:
        values.update(move)
        ia.draw(fig, axes, ia.settings(**values))
        frame = pixels(frames.png())
        assert differing(frame, full_draw(fig)) <= DIFFERING, move
        if last is not None:
            assert differing(frame, last) > 1e-4, move        # the curves moved
        last = frame
    assert frames.frames == len(MOVES) and frames.redrawn == 1


def test_a_move_that_changes_the_limits_draws_the_background_again(figure):
    """Doubling the bath concentration doubles the curves: the axes rescale, the background
    (ticks and their labels) is drawn again, and the frame is again the full draw."""
    fig, axes = figure
    frames = Frames(fig)
    ia.draw(fig, axes, ia.settings(c_b=20.0))
    frames.png()
    limits = axes["u"].get_ylim()
    ia.draw(fig, axes, ia.settings(c_b=45.0))
    frame = pixels(frames.png())
    assert axes["u"].get_ylim() != limits and frames.redrawn == 2
    assert differing(frame, full_draw(fig)) <= DIFFERING


def test_a_refusal_and_the_valid_move_after_it_are_the_full_draw(figure):
    """A refusal clears the axes and shows its message (a text); the next valid move rebuilds
    the artists: each frame is again the full draw of its state."""
    fig, axes = figure
    frames = Frames(fig)
    ia.draw(fig, axes, ia.settings(c_b=20.0))
    frames.png()
    out = ia.draw(fig, axes, ia.settings(convention="printed", c0=600.0))
    assert out["message"]
    assert differing(pixels(frames.png()), full_draw(fig)) <= DIFFERING
    ia.draw(fig, axes, ia.settings(c_b=45.0, n=10))
    assert differing(pixels(frames.png()), full_draw(fig)) <= DIFFERING
    assert frames.redrawn == 3


def test_a_stale_background_would_be_seen(figure, monkeypatch):
    """The check above fails if the background were kept through a change of limits."""
    from hydrolab.course import frames as fr
    monkeypatch.setattr(fr, "layout", lambda fig: ())
    fig, axes = figure
    frames = Frames(fig)
    ia.draw(fig, axes, ia.settings(c_b=20.0))
    frames.png()
    ia.draw(fig, axes, ia.settings(c_b=45.0))
    assert differing(pixels(frames.png()), full_draw(fig)) > DIFFERING


@pytest.mark.parametrize("data, view, keep", [
    ((0.2, 0.9), (0.0, 1.0), True),          # inside, 70 % of the view
    ((0.2, 0.6), (0.0, 1.0), False),         # inside but 40 %: the curve would look flat
    ((-0.1, 0.9), (0.0, 1.0), False),        # past the view
    ((0.5, 0.5), (0.0, 1.0), False),         # no span
    ((0.9, 0.2), (1.0, 0.0), True),          # either order
])
def test_an_axes_keeps_its_limits_only_while_its_data_fill_them(data, view, keep):
    assert fills(data, view) is keep


def test_the_sticky_limits_follow_the_data_when_they_leave(figure):
    fig, axes = figure
    ax = axes["c"]
    line, = ax.plot([0.0, 1.0], [0.0, 10.0])
    rescale(ax)
    lo, hi = ax.get_ylim()
    line.set_data([0.0, 1.0], [0.0, 9.0])            # still fills them: kept
    rescale(ax)
    assert ax.get_ylim() == (lo, hi)
    line.set_data([0.0, 1.0], [0.0, 30.0])           # past them: rescaled to hold the data
    rescale(ax)
    assert ax.get_ylim()[1] >= 30.0
    line.set_data([0.0, 1.0], [0.0, 3.0])            # a tenth of them: rescaled down
    rescale(ax)
    assert ax.get_ylim()[1] < 6.0
