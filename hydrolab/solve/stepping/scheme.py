"""The protocol every time scheme follows.

A scheme advances the state vector y = [u, c] from the last states to t1:
``step(ops, past, t1, k)`` with ``ops`` the :class:`Operators` of the system, ``past`` the
last :attr:`history` states as (t, y) pairs (the last one at t0 < t1) and ``k`` the index of
the step (1 for the first).  ``theta`` is the weight of the new level in the conservation
rows (for the monotonicity bound), ``order`` the theoretical order of the global error.  Adding a scheme is one class in one file, registered in
``hydrolab/solve/stepping/__init__.py``.
"""
from __future__ import annotations

from typing import Protocol, Sequence

import numpy as np

from .operators import Operators


class Scheme(Protocol):
    name: str
    theta: float
    history: int
    order: float

    def step(self, ops: Operators, past: Sequence[tuple[float, np.ndarray]], t1: float,
             k: int) -> np.ndarray: ...
