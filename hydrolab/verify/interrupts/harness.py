"""Running the trials: a child started with its marks on a pipe, signalled at a random moment
of its phase, and each outcome judged (see the package docstring)."""
from __future__ import annotations

import os
import random
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

from .cases import CASES, CHILD, Case
from .judge import run_set_whole, snapshot, sweep_whole


def _as_in_a_terminal() -> None:
    """SIGINT and SIGTERM at their defaults in the child, as in a terminal (a harness started
    in the background inherits SIGINT ignored, and Python would then keep ignoring it)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def start(argv: list, cwd: Path):
    read, write = os.pipe()
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(write), *argv], cwd=cwd,
                             pass_fds=(write,), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True, start_new_session=True, preexec_fn=_as_in_a_terminal)
    os.close(write)
    return child, read


def marks(read: int, child, until: str | None, timeout: float = 300.0) -> list:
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


@dataclass
class Tally:
    """Outcomes of one phase's trials."""

    right: int = 0
    finished_first: int = 0
    wrong: list = field(default_factory=list)


def _prepare(case: Case, folder: Path) -> tuple[list, dict]:
    """The argv, a previous result set in place (for a run), and each phase's length (s)."""
    argv = case.make(folder)
    child, read = start(argv, folder)
    seen = marks(read, child, None)
    child.wait()
    os.close(read)
    if child.returncode != 0:
        raise RuntimeError(f"the unsignalled run failed: {child.stderr.read()[-2000:]}")
    lengths = {}
    for name, t in seen:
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
    before = snapshot(folder)
    child, read = start(argv, folder)
    try:
        seen = marks(read, child, f"enter {case.phase}")
        time.sleep(rng.uniform(0.0, length))
        sent = time.monotonic()
        _signal(child, sig)
        try:
            _, err = child.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            os.killpg(child.pid, signal.SIGKILL)
            child.communicate()
            return "still running 60 s after the signal"
        seen += marks(read, child, None, timeout=1.0)
    finally:
        os.close(read)
    if (f"enter {case.phase}", ) not in [(name,) for name, _ in seen]:
        return f"phase never entered: {err[-300:]}"
    whole = run_set_whole(folder, before) if case.kind == "run" else sweep_whole(folder)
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
        rows.append(f"| {name} | {CASES[name].what} | {t.right} | {t.finished_first} | {len(t.wrong)} |")
    wrong = [f"- {name}: {w}" for name, t in tallies.items() for w in t.wrong]
    return "\n".join(rows + ([""] + wrong if wrong else []))
