"""How this process keeps freed memory: glibc's malloc, set once when hydrolab is imported.

A run's set-up (the plan, the assembly, the reductions, the factorizations) makes arrays of
0.1 to 30 MB and frees them a few milliseconds later.  By default glibc returns memory to the
system as soon as the free memory at the top of its heap passes a trim threshold (twice the
largest array it has served by ``mmap``, 128 KiB at start), and the next array of the set-up
is paged in afresh, one minor page fault per 4 KiB page.  On the 2-core machine this project
is measured on, a page fault costs about 3 µs: a 16 × 16 Q9 plate run (3,267 unknowns, 100
BDF2 steps) took about 5,100 of them, some 16 ms of its 100 (counted with ``getrusage``;
1,100-2,000 once the run kept fewer copies of its index arrays).
Arrays below :data:`MMAP_MIB` served from the heap, and up to :data:`TRIM_MIB` of free memory
kept there, take that run to no page fault at all (81-90 ms).  These are the values glibc's
own rule reaches after its first large frees (its mmap threshold grows to 32 MiB at most),
set from the start.  Lower ones cost the middle sizes: with 8 and 32 MiB every array of a
10⁵-unknown run (10-30 MB) was mapped afresh, and its assembly took 0.24-0.38 s against
0.12-0.17 s, its first factorization 0.93 s against 0.71 s.

The cost: up to :data:`TRIM_MIB` of memory the process has freed stays resident (the peak of
a 10⁵-unknown run 382 → 414 MiB; at 10⁶ unknowns, whose arrays are larger and mapped, 3222 →
3211 MiB).  Set the environment variable ``HYDROLAB_MALLOC=system`` before importing
hydrolab to keep the system's own settings; other C libraries (musl, macOS, Windows) are left
as they are.
"""
from __future__ import annotations

import ctypes
import os
import sys

from .errors import InputError

MMAP_MIB = 32        # arrays below this come from the heap, larger ones are mapped
TRIM_MIB = 64        # free memory kept at the top of the heap before it is returned
SETTINGS = ("tuned", "system")     # the values of HYDROLAB_MALLOC ("tuned" by default)

_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3     # mallopt's parameter numbers (malloc.h)

#: whether the thresholds were set (by :func:`keep_freed_memory`, which importing hydrolab calls)
TUNED = False


def setting() -> str:
    """The value of ``HYDROLAB_MALLOC`` ("tuned" if unset), checked."""
    value = os.environ.get("HYDROLAB_MALLOC", "tuned") or "tuned"
    if value not in SETTINGS:
        raise InputError(f"HYDROLAB_MALLOC = {value!r} is out of range: allowed one of {SETTINGS}")
    return value


def glibc():
    """The process's C library if it is glibc (it has ``gnu_get_libc_version``), else None."""
    if not sys.platform.startswith("linux"):
        return None
    try:
        libc = ctypes.CDLL(None)
    except OSError:
        return None
    if not hasattr(libc, "gnu_get_libc_version") or not hasattr(libc, "mallopt"):
        return None
    return libc


def keep_freed_memory() -> bool:
    """Set glibc's mmap and trim thresholds to :data:`MMAP_MIB` and :data:`TRIM_MIB` unless
    ``HYDROLAB_MALLOC=system``; whether they were set."""
    global TUNED
    libc = None if setting() == "system" else glibc()
    if libc is None:
        return False
    libc.mallopt.argtypes = (ctypes.c_int, ctypes.c_int)
    TUNED = bool(libc.mallopt(_M_MMAP_THRESHOLD, MMAP_MIB << 20)
                 and libc.mallopt(_M_TRIM_THRESHOLD, TRIM_MIB << 20))
    return TUNED


__all__ = ["MMAP_MIB", "SETTINGS", "TRIM_MIB", "TUNED", "glibc", "keep_freed_memory", "setting"]
