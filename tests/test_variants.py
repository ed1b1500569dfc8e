"""The shared grader of answer variants leaves the process as it found it: it runs a
notebook's cells headless, and a later test on the same worker (the Voila page, whose sliders
must open their widgets) must not inherit that."""
import os

import pytest

import variants
from hydrolab.course.widgets import HEADLESS


@pytest.mark.parametrize("before", [None, "0"])
def test_grading_restores_the_headless_setting(monkeypatch, before):
    if before is None:
        monkeypatch.delenv(HEADLESS, raising=False)
    else:
        monkeypatch.setenv(HEADLESS, before)
    seen = {}
    real = variants._grade

    def spy(stem, answers, code):
        seen["during"] = os.environ.get(HEADLESS)
        return real(stem, answers, code)
    monkeypatch.setattr(variants, "_grade", spy)
    assert variants.grade("00_overview", {}, code=[]) == {}
    assert seen["during"] == "1"
    assert os.environ.get(HEADLESS) == before
