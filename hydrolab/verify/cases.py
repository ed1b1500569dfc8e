"""A verification case: a problem, the time span it runs over and its exact fields."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable


@dataclass(frozen=True)
class Case:
    """``problem`` run from ``t1`` to ``t2`` (s); ``exact(name, t)`` returns the exact field
    ``name`` ("u" or "c") at time t as a function of coordinates (x (n,) in 1D, (n, dim)
    otherwise); ``params`` what built it."""

    problem: object
    t1: float
    t2: float
    exact: Callable
    params: dict = field(default_factory=dict)
