"""The allocator setting made at import: a run's set-up arrays are not paged in afresh each
time (glibc), the setting can be turned off, and a bad value is refused by name."""
import json
import os
import subprocess
import sys

import pytest

from hydrolab import allocator
from hydrolab.errors import InputError

GLIBC = allocator.glibc() is not None

#: three runs of a 16 × 16 Q9 plate (3,267 unknowns, 100 BDF2 steps), counting the minor page
#: faults of the third: the first two leave the heap as a run needs it
RUN = """
import json, resource, sys
import numpy as np
import hydrolab as hl
from hydrolab import allocator
from hydrolab.fem.elements import get
from hydrolab.problem import Dirichlet, rollers

def run():
    mesh = hl.rectangle(1e-3, 1e-3, 16, 16, "q9")
    p = hl.Problem(mesh, get("q9"), hl.Material(), dirichlet=rollers("left", "right", "bottom")
                   + (Dirichlet("c", "top", hl.step(10.0)),))
    for _ in hl.integrate(p, np.linspace(0.0, 10.0, 101), "bdf2"):
        pass

run(); run()
before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
run()
print(json.dumps({"tuned": allocator.TUNED,
                  "faults": resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before}))
"""


def _faults(setting: str) -> dict:
    env = {**os.environ, "HYDROLAB_MALLOC": setting, "PYTHONWARNINGS": "ignore"}
    out = subprocess.run([sys.executable, "-c", RUN], env=env, capture_output=True, text=True,
                         timeout=120, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


@pytest.mark.skipif(not GLIBC, reason="the setting is glibc's")
def test_a_repeated_run_reuses_its_memory_instead_of_paging_it_in_again():
    """A 16 × 16 Q9 plate run (3,267 unknowns, 100 BDF2 steps) makes arrays of 0.03-1.2 MB:
    with the system's settings the heap is trimmed between them and 1,100-2,000 pages are
    faulted in again in every run (measured); tuned, none or a handful (1-4 measured; a page
    is 4 KiB, so 100 faults would be 0.4 MB).  (An 8 × 8 plate faulted only 280-480 pages
    with the system's settings once its run held fewer copies of its index arrays: too close
    to the bound.)"""
    tuned, system = _faults("tuned"), _faults("system")
    assert tuned["tuned"] and not system["tuned"]
    assert tuned["faults"] <= 100
    assert system["faults"] >= 3 * max(tuned["faults"], 100)     # what the setting is for


def test_a_bad_setting_is_refused_by_name(monkeypatch):
    monkeypatch.setenv("HYDROLAB_MALLOC", "fast")
    with pytest.raises(InputError, match=r"HYDROLAB_MALLOC = 'fast' is out of range.*'tuned', 'system'"):
        allocator.keep_freed_memory()


def test_system_leaves_the_allocator_alone(monkeypatch):
    monkeypatch.setenv("HYDROLAB_MALLOC", "system")
    assert allocator.keep_freed_memory() is False
    assert allocator.setting() == "system"


def test_the_readme_and_the_conventions_quote_the_settings():
    """The front door and the conventions say what importing hydrolab sets."""
    from pathlib import Path
    root = Path(__file__).resolve().parents[1]
    for page in ("README.md", "docs/conventions.md"):
        text = " ".join((root / page).read_text().split())
        assert f"below {allocator.MMAP_MIB} MiB" in text and f"{allocator.TRIM_MIB} MiB" in text, page
        assert "HYDROLAB_MALLOC=system" in text, page
