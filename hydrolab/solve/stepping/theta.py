"""The θ family on the conservation rows, with equilibrium (31) enforced at t_{n+1}: the usual
choice for this differential-algebraic system (θ = 1 backward Euler, ½ Crank–Nicolson)."""
from __future__ import annotations

from dataclasses import dataclass



@dataclass(frozen=True)
class Theta:
    """(X ċ + c0β Mᵀu̇)_{n+½} weighted by θ: rows of (32) with the diffusion and the flux at
    θ·new + (1 − θ)·old; (31) at the new time."""

    theta: float = 1.0
    name: str = "theta"
    history: int = 1

    @property
    def order(self) -> float:
        """The theoretical order: 2 for θ = ½, else 1."""
        return 2.0 if self.theta == 0.5 else 1.0

    def step(self, ops, past, t1: float, k: int):
        t0, y0 = past[-1]
        th = self.theta
        dt = ops.canonical(t1 - t0)
        fs1, fc1 = ops.loads(t1)                # at the grid's time, as every scheme
        if th == 1.0:                           # backward Euler: no old diffusion or loads
            rhs_c = ops.content((1.0, y0)) + dt * fc1
        else:
            _, fc0 = ops.loads(t0)
            rhs_c = (ops.content((1.0, y0)) - (1 - th) * dt * ops.diffusion_of(y0)
                     + dt * (th * fc1 + (1 - th) * fc0))
        build = lambda: ops.step_matrix(1.0, 1.0, th * dt)
        return ops.solve(("theta", th, dt), build, fs1, rhs_c, t1, w_diffusion=th * dt, size=dt,
                         guess=y0)


BACKWARD_EULER = Theta(1.0, "backward-euler")
CRANK_NICOLSON = Theta(0.5, "crank-nicolson")
