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
