"""Interrupts at random moments: ``hydrolab run`` and ``hydrolab sweep`` signalled (SIGINT to
the process group, as Ctrl-C in a terminal does; SIGTERM to the process, as ``kill`` does) at a
random moment inside one phase of the work, many times, each outcome checked.

A phase is timed by marks the child writes on a pipe as it enters and leaves the function
that does the phase (the marks are the only change to the child; the package runs as
shipped).  One unsignalled run measures each phase's length; each trial then waits for the
phase's entry mark and sends the signal after a uniform random fraction of that length.

An outcome is right when the child ends with 130 (SIGINT) or 143 (SIGTERM), stderr is the
one line ``hydrolab: interrupted; ...`` (or ``terminated``) with no traceback and no
``Exception ignored``, no temporary folder or lock is left, and the results are whole: for a
run, the previous set of files byte for byte, or the complete new set (when the signal came
after the publishing renames had begun, which hold it back until the set is complete); for a
sweep, a store that opens, with every point marked done holding finite outputs.  A trial
whose child had finished (returned from the command) before the signal was sent is counted
apart; one that exits 0 after it was sent lost the signal, and is wrong.

``python -m hydrolab.verify.interrupts [TRIALS]`` prints the counts per phase (default 20).
"""
from __future__ import annotations

import os
import random
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import textwrap
import time
from dataclasses import dataclass, field
from pathlib import Path

from ..course.examples import SCENES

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
    """One phase to interrupt: the command's arguments (after ``hydrolab``), the phase's
    mark, and how a scene or sweep file is made in a folder."""

    phase: str
    make: object                          # folder -> argv
    kind: str = "run"                     # "run" or "sweep"


def _scene(folder: Path, name: str, changes: dict, previous: dict | None = None) -> Path:
    """A shipped scene with text replacements, written as ``folder/s.toml``; ``previous``
    replacements make the previous set (other numbers, the same name)."""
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


def _sweep(folder: Path) -> list:
    path = folder / "sweep.toml"
    path.write_text(f'scene = "{SCENES / "gallery_terzaghi_1d.toml"}"\nstore = "runs.zarr"\n'
                    '[[parameter]]\npath = "geometry.n_el"\nvalues = [8, 16, 24, 32]\n'
                    '[[parameter]]\npath = "time.n_steps"\nvalues = [200, 400, 600]\n'
                    '[[output]]\nkind = "final"\nprobe = "base"\n')
    return ["sweep", str(path), "--workers", "2", "--quiet"]


CASES = {
    "assembly": Case("assembly", _plate),
    "steps": Case("steps", _plate),
    "newton": Case("steps", _newton),
    "npz": Case("npz", _plate),
    "h5": Case("h5", _long_line),
    "sweep": Case("sweep", _sweep, "sweep"),
}


def _as_in_a_terminal() -> None:
    """SIGINT and SIGTERM at their defaults in the child, as in a terminal (a harness started
    in the background inherits SIGINT ignored, and Python would then keep ignoring it)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _start(argv: list, cwd: Path):
    read, write = os.pipe()
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(write), *argv], cwd=cwd,
                             pass_fds=(write,), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True, start_new_session=True, preexec_fn=_as_in_a_terminal)
    os.close(write)
    return child, read


def _marks(read: int, child, until: str | None, timeout: float = 300.0) -> list:
    """(mark, time) read from the pipe until the mark ``until`` (or the pipe closes)."""
    seen, buffer, end = [], b"", time.monotonic() + timeout
    while time.monotonic() < end:
        ready, _, _ = select.select([read], [], [], 0.5)
        if not ready:
            continue
        chunk = os.read(read, 4096)
        if not chunk:
            break
        buffer += chunk
        while b"\n" in buffer:
            line, buffer = buffer.split(b"\n", 1)
            name, at = line.decode().rsplit("@", 1)       # the child's own clock (system-wide)
            seen.append((name, float(at)))
            if seen[-1][0] == until:
                return seen
    return seen


def _snapshot(folder: Path) -> dict:
    """Every file below ``folder/out`` (or the sweep's folder): name -> bytes."""
    out = folder / "out"
    return {p.relative_to(out).as_posix(): p.read_bytes() for p in sorted(out.rglob("*"))
            if p.is_file()} if out.exists() else {}


def _run_set_whole(folder: Path, before: dict) -> str:
    """'previous' or 'new' when the result set is one whole set, else what is wrong."""
    import meshio
    import numpy as np
    now = _snapshot(folder)
    left = [n for n in now if n.startswith(".")]
    if left:
        return f"left behind: {left}"
    if now == before:
        return "previous"
    if sorted(now) != sorted(before):
        return f"files {sorted(now)} instead of {sorted(before)}"
    out = folder / "out"
    npz = next(out.glob("*.npz"))
    with np.load(npz) as z, meshio.xdmf.TimeSeriesReader(str(npz.with_suffix(".xdmf"))) as r:
        r.read_points_cells()
        if r.num_steps != z["times"].size:
            return "mixed: the xdmf and the npz hold different levels"
        t, data, _ = r.read_data(r.num_steps - 1)
        if not np.array_equal(data["c"], z["c"][-1]):
            return "mixed: the h5 and the npz differ"
    changed = [n for n in now if now[n] != before[n]]
    return "new" if changed else "previous"


def _sweep_whole(folder: Path) -> str:
    import numpy as np
    import xarray as xr
    store = folder / "runs.zarr"
    if not store.exists():
        return "previous"
    ds = xr.open_zarr(store, consolidated=True).load()
    done = ds["status"].values == 1
    if not np.isfinite(ds["final_base_c"].values[done]).all():
        return "a point marked done without its output"
    return f"{int(done.sum())} of {done.size} points stored"


@dataclass
class Tally:
    """Outcomes of one phase's trials."""

    right: int = 0
    finished_first: int = 0
    wrong: list = field(default_factory=list)


def _prepare(case: Case, folder: Path) -> tuple[list, dict]:
    """The argv, a previous result set in place (for a run), and each phase's length (s)."""
    argv = case.make(folder)
    child, read = _start(argv, folder)
    marks = _marks(read, child, None)
    child.wait()
    os.close(read)
    if child.returncode != 0:
        raise RuntimeError(f"the unsignalled run failed: {child.stderr.read()[-2000:]}")
    lengths = {}
    for name, t in marks:
        verb, phase = name.split(" ", 1)
        lengths[phase] = lengths.get(phase, 0.0) + (t if verb == "leave" else -t)
    return argv, lengths


def _signal(child, sig: int) -> None:
    if child.poll() is None:
        if sig == signal.SIGINT:
            os.killpg(child.pid, sig)            # Ctrl-C: the whole foreground group
        else:
            os.kill(child.pid, sig)


def trial(case: Case, folder: Path, argv: list, length: float, sig: int, rng) -> str | None:
    """One signalled run; None when right, "finished" when it ended before the signal, else
    what is wrong."""
    if case.kind == "sweep":
        shutil.rmtree(folder / "runs.zarr", ignore_errors=True)     # every point pending
    before = _snapshot(folder)
    child, read = _start(argv, folder)
    try:
        seen = _marks(read, child, f"enter {case.phase}")
        time.sleep(rng.uniform(0.0, length))
        sent = time.monotonic()
        _signal(child, sig)
        try:
            _, err = child.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            os.killpg(child.pid, signal.SIGKILL)
            child.communicate()
            return "still running 60 s after the signal"
        seen += _marks(read, child, None, timeout=1.0)
    finally:
        os.close(read)
    if (f"enter {case.phase}", ) not in [(name,) for name, _ in seen]:
        return f"phase never entered: {err[-300:]}"
    whole = _run_set_whole(folder, before) if case.kind == "run" else _sweep_whole(folder)
    if whole not in ("previous", "new") and not whole.endswith("stored"):
        return whole
    returned = [at for name, at in seen if name.startswith("returned")]
    if returned and returned[0] < sent:
        return "finished"             # done before the signal (killed, or not, while exiting)
    if child.returncode == 0:
        return "the signal was lost: exit 0"
    status = {signal.SIGINT: 130, signal.SIGTERM: 143}[sig]
    word = "interrupted" if sig == signal.SIGINT else "terminated"
    lines = err.strip().splitlines()
    if child.returncode != status or len(lines) != 1 or not lines[0].startswith(f"hydrolab: {word}"):
        return f"exit {child.returncode}, stderr {err.strip()[-400:]!r}"
    return None


def measure(names, trials: int = 20, seed: int = 0, say=print) -> dict:
    """{phase: Tally} after ``trials`` signalled runs of each named case (SIGINT and SIGTERM
    alternating)."""
    rng = random.Random(seed)
    tallies = {}
    for name in names:
        case = CASES[name]
        tally = tallies[name] = Tally()
        with tempfile.TemporaryDirectory() as tmp:
            folder = Path(tmp)
            argv, lengths = _prepare(case, folder)
            say(f"{name}: phase {case.phase!r} lasts {lengths[case.phase]:.2f} s unsignalled")
            for k in range(trials):
                sig = (signal.SIGINT, signal.SIGTERM)[k % 2]
                outcome = trial(case, folder, argv, lengths[case.phase], sig, rng)
                if outcome is None:
                    tally.right += 1
                elif outcome == "finished":
                    tally.finished_first += 1
                else:
                    tally.wrong.append(f"{signal.Signals(sig).name}: {outcome}")
                    say(f"  {name} trial {k}: {tally.wrong[-1]}")
    return tallies


def format_table(tallies: dict, trials: int) -> str:
    """The counts as a Markdown table, with what each phase is and every wrong outcome."""
    rows = [f"{trials} trials per phase, SIGINT (to the process group) and SIGTERM (to the "
            "process) alternating, each at a uniform random moment of the phase.", "",
            "| phase | what runs | right | finished before the signal | wrong |",
            "|---|---|---|---|---|"]
    for name, t in tallies.items():
        rows.append(f"| {name} | {WHAT[name]} | {t.right} | {t.finished_first} | {len(t.wrong)} |")
    wrong = [f"- {name}: {w}" for name, t in tallies.items() for w in t.wrong]
    return "\n".join(rows + ([""] + wrong if wrong else []))


#: what each case runs, for the table
WHAT = {"assembly": "Example 3's plate, 264 × 48 Q4: scene read, problem built, first state",
        "steps": "the same plate's 40 backward-Euler steps",
        "newton": "Example 2's layer at finite strain (rung 2), 400 Newton steps",
        "npz": "the plate's .npz written", "h5": "Example 2's layer, 4001 levels: the .h5 and .xdmf written",
        "sweep": "a 12-point sweep on 2 Dask workers (after the cluster starts)"}


if __name__ == "__main__":
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 20
    names = sys.argv[2:] or list(CASES)
    print(format_table(measure(names, n), n))
