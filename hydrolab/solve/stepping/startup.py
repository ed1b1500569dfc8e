"""Start-up steps: the first steps of a scheme taken by backward Euler (to damp, say, the
oscillations Crank–Nicolson keeps after a sudden load)."""
from __future__ import annotations

from dataclasses import dataclass

from .theta import BACKWARD_EULER


@dataclass(frozen=True)
class WithStartup:
    """``scheme`` after ``steps`` backward-Euler steps."""

    scheme: object
    steps: int

    @property
    def name(self) -> str:
        return self.scheme.name

    @property
    def theta(self) -> float:
        return self.scheme.theta

    @property
    def order(self) -> float:
        return self.scheme.order

    @property
    def history(self) -> int:
        return self.scheme.history

    def step(self, ops, past, t1: float, k: int):
        if k <= self.steps:
            return BACKWARD_EULER.step(ops, past, t1, k)
        return self.scheme.step(ops, past, t1, k)
