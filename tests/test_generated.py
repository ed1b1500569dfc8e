import subprocess
import sys
from pathlib import Path

import pytest

from hydrolab.derive import codegen

GENERATED = {"kernels": ("TARGET", "render"), "plane": ("TARGET_PLANE", "render_plane"),
             "mms": ("TARGET_MMS", "render_mms"), "mms_line": ("TARGET_MMS_LINE", "render_mms_line"),
             "content": ("TARGET_CONTENT", "render_content"), "mms_axi": ("TARGET_MMS_AXI", "render_mms_axi"),
             "mms_finite": ("TARGET_MMS_FINITE", "render_mms_finite"),
             "finite": ("TARGET_FINITE", "render_finite")}


@pytest.mark.parametrize("name", GENERATED)
def test_generated_modules_match_the_sympy_derivation(name):
    """Drift test: regenerating in memory gives the committed file byte for byte (one test per
    generated module, so that the derivations run side by side on the test workers)."""
    target, render = GENERATED[name]
    assert Path(getattr(codegen, target)).read_text() == getattr(codegen, render)()


def test_runtime_does_not_import_sympy_nor_the_sweep_stack():
    """Every module outside hydrolab/derive imports without sympy; and outside the sweep's
    engine and store, without Dask, xarray or Zarr (the sweep is an extra)."""
    code = ("import importlib, pkgutil, sys, hydrolab\n"
            "skip = ('hydrolab.derive', 'hydrolab.sweep.engine', 'hydrolab.sweep.store')\n"
            "for m in pkgutil.walk_packages(hydrolab.__path__, 'hydrolab.'):\n"
            "    if not m.name.startswith(skip):\n"
            "        importlib.import_module(m.name)\n"
            "print(sorted(k for k in ('sympy', 'dask', 'distributed', 'xarray', 'zarr') if k in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
