"""Sliders as data (hydrolab.course.widgets): live ipywidgets with the described ranges, or,
headless, one call with the described values and no widget at all."""
import pytest

from hydrolab.course import widgets

CONTROLS = {"n": widgets.Slider("n", 8, 4, 24, step=2, integer=True),
            "dt": widgets.Slider("dt", 2000.0, 2, 4, log=True),
            "nu": widgets.Slider("nu", 0.1, 0.0, 0.45, step=0.05),
            "scheme": widgets.Choice("scheme", ("bdf2", "backward-euler"))}


def test_headless_calls_once_with_the_values_and_makes_no_widget(monkeypatch):
    ipywidgets = pytest.importorskip("ipywidgets")
    monkeypatch.setenv(widgets.HEADLESS, "1")
    made = []
    monkeypatch.setattr(ipywidgets.Widget, "__init__",
                        lambda self, **kw: made.append(kw) or None)
    calls = []
    assert widgets.interact(lambda **v: calls.append(v) or "drawn", **CONTROLS) == "drawn"
    widgets.panel(lambda **v: calls.append(v), CONTROLS)
    assert calls == [{"n": 8, "dt": 2000.0, "nu": 0.1, "scheme": "bdf2"}] * 2 and made == []


@pytest.mark.parametrize("value", ["", "0"])
def test_live_widgets_have_the_described_types_and_ranges(monkeypatch, value):
    ipywidgets = pytest.importorskip("ipywidgets")
    monkeypatch.setenv(widgets.HEADLESS, value)
    assert not widgets.headless()
    made = {k: c.widget() for k, c in CONTROLS.items()}
    assert isinstance(made["n"], ipywidgets.IntSlider) and made["n"].step == 2
    assert isinstance(made["dt"], ipywidgets.FloatLogSlider) and made["dt"].value == 2000.0
    assert (made["dt"].min, made["dt"].max) == (2, 4)
    assert isinstance(made["nu"], ipywidgets.FloatSlider) and made["nu"].max == 0.45
    assert made["scheme"].options == ("bdf2", "backward-euler") and made["scheme"].value == "bdf2"
    box = widgets.panel(lambda **v: None, CONTROLS, columns=2)
    assert isinstance(box, ipywidgets.VBox) and len(box.children[0].children) == 2


def _image(settings: dict):
    """A 2 × 3 RGBA image whose colour says which settings drew it."""
    import numpy as np
    shade = (37 * settings["n"] + int(settings["dt"]) // 1000 + len(settings["scheme"])) % 256
    return np.full((2, 3, 4), shade, dtype=np.uint8), f"n = {settings['n']}"


def test_stills_draw_each_value_once_side_by_side_with_a_caption(monkeypatch):
    """Headless: one row per control named, each state drawn with the others at their values,
    the default drawn once for all the rows, the images side by side in one PNG."""
    import io

    import numpy as np
    from PIL import Image
    monkeypatch.setenv(widgets.HEADLESS, "1")
    calls = []

    def render(**settings):
        calls.append(settings)
        return _image(settings)
    rows = widgets.stills(render, CONTROLS, {"n": (4, 8, 24), "scheme": ("bdf2", "backward-euler")},
                          gap=2)
    assert len(rows) == 2 and len(calls) == 4                   # the default (n = 8, bdf2) once
    assert {"n": 4, "dt": 2000.0, "nu": 0.1, "scheme": "bdf2"} in calls
    assert {"n": 8, "dt": 2000.0, "nu": 0.1, "scheme": "backward-euler"} in calls
    (caption, png), (caption2, png2) = rows
    assert caption.startswith("**n** — 4: n = 4; 8 (default): n = 8; 24: n = 24")
    assert caption2.startswith("**scheme** — bdf2 (default): n = 8; backward-euler: n = 8")
    row = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))
    assert row.shape == (2, 3 * 3 + 2 * 2, 3)                  # three images, two gaps
    for k, n in enumerate((4, 8, 24)):
        want = _image({"n": n, "dt": 2000.0, "scheme": "bdf2"})[0][0, 0, 0]
        assert np.all(np.abs(row[:, 5 * k:5 * k + 3].astype(int) - want) <= 2)     # the palette's rounding
    assert np.all(row[:, 3:5] == 255)
    assert np.asarray(Image.open(io.BytesIO(png2))).shape[1] == 2 * 3 + 2


def test_stills_stacked_one_above_the_other_at_their_resolution(monkeypatch):
    import io

    import numpy as np
    from PIL import Image
    monkeypatch.setenv(widgets.HEADLESS, "1")
    (_, png), = widgets.stills(lambda **s: _image(s), CONTROLS, {"n": (4, 8, 24)}, gap=2,
                               stacked=True, dpi=110)
    image = Image.open(io.BytesIO(png))
    assert np.asarray(image.convert("RGB")).shape == (3 * 2 + 2 * 2, 3, 3)   # three images, two gaps
    assert [round(v) for v in image.info["dpi"]] == [110, 110]


@pytest.mark.parametrize("value", ["", "0"])
def test_live_there_are_no_stills_and_nothing_is_drawn(monkeypatch, value):
    monkeypatch.setenv(widgets.HEADLESS, value)
    drawn = []
    assert widgets.stills(lambda **v: drawn.append(v), CONTROLS, {"n": (4, 8)}) == []
    assert drawn == []


def test_a_picture_is_displayed_headless_and_swapped_in_an_image_live(monkeypatch, capsys):
    """``picture``: headless, the PNG is displayed and the note printed; live, an image widget
    holds the PNG and an HTML widget the note, both set again on each move; an error shows
    its traceback as the note and keeps the last picture."""
    ipywidgets = pytest.importorskip("ipywidgets")
    shown = []
    monkeypatch.setattr("IPython.display.display", lambda *a, **k: shown.extend(a))

    def draw(**v):
        if v["n"] == 20:
            raise ValueError("n = 20 refused")
        return bytes([v["n"]]), f"n = {v['n']}"
    monkeypatch.setenv(widgets.HEADLESS, "1")
    assert widgets.panel(draw, CONTROLS, picture=True) is None
    assert shown[0].data == bytes([8]) and capsys.readouterr().out == "n = 8\n"
    monkeypatch.setenv(widgets.HEADLESS, "0")
    controls, image, note = widgets.panel(draw, CONTROLS, picture=True).children
    assert isinstance(image, ipywidgets.Image) and image.value == bytes([8])
    assert note.value == "<pre>n = 8</pre>"
    controls.children[0].children[0].value = 12
    assert image.value == bytes([12]) and note.value == "<pre>n = 12</pre>"
    controls.children[0].children[0].value = 20
    assert image.value == bytes([12]) and "ValueError: n = 20 refused" in note.value
