"""The paper's Eq. (38) taken literally: θ on both rows and the load vector at t_{n+1}.

``printed=True``: as printed, −X on the right and K_c = −∫ ∇Nᵀ D ∇N (it blows up: see
``04_fe_1d``); ``printed=False``: the signs derived in ``03_weak_form`` (+X, +K_c).  The
coupling sign is the material's: ``Material(convention="printed")`` gives the +RT M printed
in (38).  The step matrix is not symmetric after scaling: solved by LU.
"""
from __future__ import annotations

from dataclasses import dataclass



@dataclass(frozen=True)
class Literal38:
    theta: float = 0.5
    printed: bool = True
    name: str = "paper-printed"
    history: int = 1
    order: float = 1.0          # the loads at t_{n+1} only: first order whatever θ

    def step(self, ops, past, t1: float, k: int):
        t0, y0 = past[-1]
        th = self.theta
        dt = ops.canonical(t1 - t0)
        fs1, fc1 = ops.loads(t1)                       # θ F1 + (1 − θ) F1 = F1
        diffusion = -ops.diffusion if self.printed else ops.diffusion
        right = ops.capacity_printed if self.printed else ops.capacity
        rhs_u = -(1 - th) * (ops.equilibrium @ y0) + fs1
        rhs_c = right @ y0 - (1 - th) * dt * (diffusion @ y0) + dt * fc1
        build = lambda: ops.step_matrix(th, 1.0, -th * dt if self.printed else th * dt)
        return ops.solve((self.name, th, dt), build, rhs_u, rhs_c, t1, theta_u=th,
                         solver="lu", size=dt)

