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

from .cases import CASES, CHILD, Case, sweep_folder
from .harness import Tally, marks, start, format_table, measure, trial
from .judge import run_set_whole, snapshot, sweep_whole

__all__ = ["CASES", "CHILD", "Case", "Tally", "format_table", "marks", "measure", "run_set_whole",
           "snapshot", "start", "sweep_folder", "sweep_whole", "trial"]
