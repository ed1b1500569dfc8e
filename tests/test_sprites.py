"""Texts and legends pasted from pictures (``hydrolab.course.sprites``) look as drawn: each
frame of a sequence of changes equals, to two levels of 255 in every pixel, the frame whose
texts and legends are drawn each time, and a picture is drawn anew whenever anything its
artist shows changes (text, colour, place, a legend's sample lines or its "best" place).
The frames' PNG writer (``frames.png_bytes``) is read back exactly."""
import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from PIL import Image  # noqa: E402

from hydrolab.course import interactive as ia  # noqa: E402
from hydrolab.course import sprites  # noqa: E402
from hydrolab.course.frames import Frames, png_bytes  # noqa: E402

#: a picture is blended over the canvas once, where Agg blends each glyph and patch into it:
#: two roundings to 8 bits, one level each
LEVELS = 2


def pixels(data: bytes) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(data)).convert("RGBA")).astype(int)


def drawn_each_time(frames: Frames) -> Frames:
    """``frames`` with its texts and legends drawn at every frame (no pictures)."""
    frames.sprites.draw = lambda artist, renderer, rgba, box=None: artist.draw(renderer)
    return frames


def twin_frames(build, changes):
    """The frames of two figures made by ``build()`` -> (fig, state), one pasting pictures and
    one drawing every text, after each of ``changes`` (callables of (fig, state))."""
    out = []
    for paste in (True, False):
        fig, state = build()
        frames = Frames(fig) if paste else drawn_each_time(Frames(fig))
        shots = [pixels(frames.png())]
        for change in changes:
            change(fig, state)
            shots.append(pixels(frames.png()))
        out.append((shots, frames))
        plt.close(fig)
    return out


def assert_same_look(pasted, drawn):
    for k, (a, b) in enumerate(zip(pasted, drawn)):
        gap = int(np.abs(a - b).max())
        assert gap <= LEVELS, f"frame {k}: {gap} levels off the frame drawn in full"


def test_slider_frames_pasted_look_as_drawn():
    """The course's slider figure over moves that keep and that change its texts."""
    moves = [{"E": 1.01e6}, {"E": 1.02e6}, {"nu": 0.15}, {"dt": 3000.0}, {"c_b": 35.0}]

    def build():
        fig, axes = ia.make_figure()
        ia.draw(fig, axes, ia.settings())
        return fig, (axes, {})

    def move(values):
        def change(fig, state):
            axes, now = state
            now.update(values)
            ia.draw(fig, axes, ia.settings(**now))
        return change
    (pasted, frames), (drawn, _) = twin_frames(build, [move(v) for v in moves])
    assert_same_look(pasted, drawn)
    assert frames.sprites.reused >= 10                     # texts came back unchanged


def _text_figure():
    fig, ax = plt.subplots(figsize=(3, 2), dpi=100)
    ax.set(xlim=(0, 1), ylim=(0, 1))
    line, = ax.plot([0, 1], [0.2, 0.8], label="a line")
    text = ax.text(0.1, 0.5, "a note", fontsize=12)
    return fig, {"ax": ax, "line": line, "text": text}


@pytest.mark.parametrize("change", [
    lambda fig, s: s["text"].set_color("C3"),                     # the colour alone
    lambda fig, s: s["text"].set_position((0.2, 0.5)),            # the place alone
    lambda fig, s: s["text"].set_text("a nose"),                  # one letter
    lambda fig, s: s["text"].set_fontsize(13),                    # the size alone
    lambda fig, s: s["text"].set_rotation(10),
    lambda fig, s: s["text"].set_alpha(0.4),
], ids=["colour", "place", "text", "size", "rotation", "alpha"])
def test_a_text_that_changes_is_drawn_anew(change):
    (pasted, _), (drawn, _) = twin_frames(_text_figure, [change])
    assert int(np.abs(drawn[1] - drawn[0]).max()) > 50        # the change shows
    assert_same_look(pasted, drawn)


def test_a_formula_read_as_plain_text_is_drawn_anew():
    """Only the math parsing of "$x^2$" changes: the formula becomes its characters."""
    def build():
        fig, state = _text_figure()
        state["text"].set_text("$x^2$")
        return fig, state
    (pasted, _), (drawn, _) = twin_frames(build, [lambda fig, s: s["text"].set_parse_math(False)])
    assert int(np.abs(drawn[1] - drawn[0]).max()) > 50
    assert_same_look(pasted, drawn)


def _legend_figure():
    fig, state = _text_figure()
    state["legend"] = state["ax"].legend(loc="best")
    return fig, state


@pytest.mark.parametrize("change", [
    lambda fig, s: s["legend"].legend_handles[0].set_color("C2"),       # its sample line
    lambda fig, s: s["legend"].get_texts()[0].set_text("b line"),
    lambda fig, s: s["line"].set_ydata([0.9, 0.9]),                      # "best" moves it
    lambda fig, s: s["legend"].get_frame().set_facecolor("C1"),
], ids=["handle", "label", "best place", "frame"])
def test_a_legend_that_changes_is_drawn_anew(change):
    (pasted, _), (drawn, _) = twin_frames(_legend_figure, [change])
    assert int(np.abs(drawn[1] - drawn[0]).max()) > 50
    assert_same_look(pasted, drawn)


def test_texts_it_cannot_describe_are_drawn_as_usual():
    fig, state = _text_figure()
    state["text"].set_bbox({"facecolor": "0.9"})
    fig.canvas.draw()
    assert sprites.key(state["text"], fig.canvas.get_renderer()) is None
    assert sprites.key(state["line"], fig.canvas.get_renderer()) is None
    plt.close(fig)


def test_pictures_kept_are_bounded():
    fig, state = _text_figure()
    frames = Frames(fig)
    for k in range(sprites.KEPT + 10):
        state["text"].set_text(f"note {k}")
        frames.png()
    assert len(frames.sprites._pictures) == sprites.KEPT
    plt.close(fig)


@pytest.mark.parametrize("alpha", [255, 128])
def test_png_reads_back_exactly(alpha):
    rng = np.random.default_rng(3)
    rgba = rng.integers(0, 256, (37, 53, 4), dtype=np.uint8)
    rgba[..., 3] = np.maximum(rgba[..., 3], alpha)
    image = Image.open(io.BytesIO(png_bytes(rgba, 110)))
    assert np.array_equal(np.asarray(image.convert("RGBA")), rgba)
    assert image.info["dpi"] == pytest.approx((110, 110), abs=0.01)
