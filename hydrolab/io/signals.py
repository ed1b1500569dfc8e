"""SIGINT and SIGTERM that cannot be lost.

Python runs a signal's handler between two bytecodes of the main thread, wherever it is; the
exception the handler raises is swallowed ("Exception ignored in ...") when that place is a
finaliser (``__del__``, a weakref callback) or a callback from C, and the program goes on as if
nothing had happened.  So the command line's handlers (:func:`raised_as_exceptions`) both
raise (KeyboardInterrupt for SIGINT, :class:`Terminated` for SIGTERM) and remember the signal;
:func:`checkpoint`, called at each time step, each time level written and before results are
published, raises it again if it was swallowed (whose report, "Exception ignored", is then
left out).  :func:`signals_held` holds both signals back
around work that must not be cut.
"""
from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading

HELD = (signal.SIGINT, signal.SIGTERM)
_caught: list[int] = []            # signals received under raised_as_exceptions, in order


class Terminated(BaseException):
    """SIGTERM, raised as an exception so that cleanups run."""


def _exception(signum: int) -> BaseException:
    return KeyboardInterrupt() if signum == signal.SIGINT else Terminated()


def _raise(signum, frame):
    _caught.append(signum)
    raise _exception(signum)


@contextlib.contextmanager
def raised_as_exceptions():
    """SIGINT and SIGTERM raised as exceptions and remembered for :func:`checkpoint` (the
    command line runs its commands inside this)."""
    if threading.current_thread() is not threading.main_thread():
        yield                                    # handlers belong to the main thread
        return
    _caught.clear()
    old = {s: signal.signal(s, _raise) for s in HELD}
    old_hook, sys.unraisablehook = sys.unraisablehook, _quiet_if_ours(sys.unraisablehook)
    try:
        yield
    finally:
        for s, handler in old.items():
            signal.signal(s, handler)
        sys.unraisablehook = old_hook
        _caught.clear()


def _quiet_if_ours(hook):
    """Python's report of an exception swallowed in a finaliser ("Exception ignored in ..."),
    except for ours: the signal is remembered and :func:`checkpoint` raises it again."""
    def report(unraisable):
        if not isinstance(unraisable.exc_value, (KeyboardInterrupt, Terminated)):
            hook(unraisable)
    return report


def checkpoint() -> None:
    """Raise again a signal received under :func:`raised_as_exceptions` whose exception was
    swallowed; nothing when there was none (and outside the command line)."""
    if _caught:
        raise _exception(_caught[0])


@contextlib.contextmanager
def signals_held():
    """Hold SIGINT and SIGTERM back around work that must not be cut (a few renames, or
    code where a signal's exception could be swallowed) and deliver them afterwards.  Yields
    the list of the signals caught so far, so that long work can stop early at a point of its
    choosing (the signal is delivered on exit).

    In the main thread the Python handlers are swapped for ones that only record the signal
    (a process-directed signal may reach any thread, so blocking the main thread's mask alone
    would not do); elsewhere (a worker thread) the thread's mask blocks them."""
    caught = []
    if threading.current_thread() is not threading.main_thread():
        old_mask = signal.pthread_sigmask(signal.SIG_BLOCK, set(HELD))
        try:
            yield caught
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, old_mask)
        return
    old = {s: signal.signal(s, lambda number, frame: caught.append(number)) for s in HELD}
    try:
        yield caught
    finally:
        for s, handler in old.items():
            signal.signal(s, handler)
        if caught:
            os.kill(os.getpid(), caught[0])          # now delivered to the usual handler
