"""Variable-step BDF2, started by one backward-Euler step."""
from __future__ import annotations

from dataclasses import dataclass


from .theta import BACKWARD_EULER


def coefficients(w: float) -> tuple[float, float, float]:
    """(a0, a1, a2) of ẏ_{n+1} ≈ (a0 y_{n+1} − a1 y_n + a2 y_{n−1})/Δt for the step ratio
    ω = Δt_n/Δt_{n−1} (Hairer, Nørsett & Wanner, *Solving ODEs I*, §III.5).

    >>> coefficients(1.0)
    (1.5, 2.0, 0.5)
    """
    return (1 + 2 * w) / (1 + w), 1 + w, w**2 / (1 + w)


@dataclass(frozen=True)
class BDF2:
    """Second order, L-stable; the first step is backward Euler, whose factor is released
    before the first BDF2 step is factored (peak memory: one step matrix's factor)."""

    name: str = "bdf2"
    theta: float = 1.0
    history: int = 2
    order: float = 2.0

    def step(self, ops, past, t1: float, k: int):
        if len(past) < 2:
            return BACKWARD_EULER.step(ops, past, t1, k)
        (t_prev, y_prev), (t0, y0) = past[-2], past[-1]
        dt, dt_prev = ops.canonical(t1 - t0), ops.canonical(t0 - t_prev)
        w = dt / dt_prev
        a0, a1, a2 = coefficients(w)
        ops.linear.release(("theta", 1.0, dt_prev))   # the start-up factor, not needed again
        fs1, fc1 = ops.loads(t1)
        rhs_c = ops.content((a1, y0), (-a2, y_prev)) + dt * fc1
        build = lambda: ops.step_matrix(1.0, a0, dt)
        return ops.solve(("bdf2", dt, w), build, fs1, rhs_c, t1, a=a0, w_diffusion=dt, guess=y0,
                         size=dt)
