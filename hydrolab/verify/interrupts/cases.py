"""The phases the harness interrupts: each a command made in a folder (a shipped scene or a
sweep, varied to make the phase long enough to hit), and the child that runs it with marks."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ...io.scene import SCENES

#: the child: marks on entry and exit of a phase's function, then the command line as shipped
CHILD = """
import contextlib, importlib, os, sys, time
FD = int(sys.argv[1])
def mark(text):
    os.write(FD, ("%s@%r\\n" % (text, time.monotonic())).encode())
def around(phase, target):
    module, attr = target.rsplit(".", 1)
    m = importlib.import_module(module)
    real = getattr(m, attr)
    def wrapped(*args, **kw):
        mark("enter " + phase)
        try:
            return real(*args, **kw)
        finally:
            mark("leave " + phase)
    setattr(m, attr, wrapped)
scene = importlib.import_module("hydrolab.io.scene")
real_load = scene.Scene.from_toml
def from_toml(*args, **kw):
    mark("enter assembly")
    return real_load(*args, **kw)
scene.Scene.from_toml = staticmethod(from_toml)
def stepping(real):
    def wrapped(*args, **kw):
        first = True
        for item in real(*args, **kw):
            if first:
                mark("leave assembly"); mark("enter steps"); first = False
            yield item
        mark("leave steps")
    return wrapped
runner = importlib.import_module("hydrolab.io.runner")
runner.integrate = stepping(runner.integrate)
around("npz", "hydrolab.io.results._save_npz")
around("h5", "hydrolab.io.xdmf.write")
engine = importlib.import_module("hydrolab.sweep.engine")
real_client = engine._client
@contextlib.contextmanager
def client(*args, **kw):
    with real_client(*args, **kw) as c:
        mark("enter sweep")
        yield c
        mark("leave sweep")
engine._client = client
from hydrolab import cli
status = cli.main(sys.argv[2:])
mark("returned %d" % status)
raise SystemExit(status)
"""


@dataclass
class Case:
    """One phase to interrupt: its mark, how the command's arguments (after ``hydrolab``)
    are made in a folder, run or sweep, and what runs (for the table)."""

    phase: str
    make: object                          # folder -> argv
    kind: str
    what: str


def _scene(folder: Path, name: str, changes: dict) -> Path:
    """A shipped scene with text replacements, written as ``folder/s.toml``."""
    text = (SCENES / f"{name}.toml").read_text()
    for old, new in changes.items():
        assert old in text, old
        text = text.replace(old, new)
    path = folder / "s.toml"
    path.write_text(text)
    return path


def _long_line(folder: Path) -> list:
    return ["run", str(_scene(folder, "example2_reduced_1d", {"n_steps = 40": "n_steps = 4000"})),
            "--out", str(folder / "out"), "--quiet"]


def _plate(folder: Path) -> list:
    changes = {"nx = 66": "nx = 264", "ny = 12": "ny = 48"}      # 16x the cells: a second's assembly
    return ["run", str(_scene(folder, "example3_traction", changes)), "--out",
            str(folder / "out"), "--quiet"]


def _newton(folder: Path) -> list:
    changes = {"n_steps = 40": "n_steps = 400",
               "[geometry]": 'model = "finite-strain"\n\n[geometry]'}
    return ["run", str(_scene(folder, "example2_reduced_1d", changes)), "--out",
            str(folder / "out"), "--quiet"]


def sweep_folder(folder: Path, steps: tuple = (200, 400, 600)) -> list:
    """The command line of a 12-point sweep (4 meshes × the 3 step counts ``steps``) written
    into ``folder``."""
    path = folder / "sweep.toml"
    path.write_text(f'scene = "{SCENES / "gallery_terzaghi_1d.toml"}"\nstore = "runs.zarr"\n'
                    '[[parameter]]\npath = "geometry.n_el"\nvalues = [8, 16, 24, 32]\n'
                    f'[[parameter]]\npath = "time.n_steps"\nvalues = {list(steps)}\n'
                    '[[output]]\nkind = "final"\nprobe = "base"\n')
    return ["sweep", str(path), "--workers", "2", "--quiet"]


CASES = {
    "assembly": Case("assembly", _plate, "run", "Example 3's plate, 264 × 48 Q4: scene read, "
                     "problem built, first state"),
    "steps": Case("steps", _plate, "run", "the same plate's 40 backward-Euler steps"),
    "newton": Case("steps", _newton, "run", "Example 2's layer at finite strain (rung 2), "
                   "400 Newton steps"),
    "npz": Case("npz", _plate, "run", "the plate's .npz written"),
    "h5": Case("h5", _long_line, "run", "Example 2's layer, 4001 levels: the .h5 and .xdmf "
               "written"),
    "sweep": Case("sweep", sweep_folder, "sweep", "a 12-point sweep on 2 Dask workers (after the "
                  "cluster starts)"),
}
