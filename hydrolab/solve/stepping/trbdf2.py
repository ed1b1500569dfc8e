"""TR-BDF2: one step of size Δt in two stages, a trapezoidal stage to t_n + γΔt and a BDF2
stage through t_n, t_n + γΔt and t_{n+1} (Bank, Coughran, Fichtner, Grosse, Rose & Smith,
*IEEE Trans. Electron Devices* 32, 1985; Hosea & Shampine, *Appl. Numer. Math.* 20, 1996).

With γ = 2 − √2 it is second order, L-stable and one-step (no start-up), and both stages
have the same step matrix: the trapezoidal stage's diffusion weight γΔt/2 equals the BDF2
stage's (1 − γ)Δt/(2 − γ) = (1 − 1/√2)Δt, so one factor per step size serves the whole run.

On the differential-algebraic system (31)-(32) the scheme acts on the ion content m(y), as
every scheme here does; equilibrium (31) holds at each stage's time.  The BDF2 stage is the
variable-step BDF2 formula (:func:`.bdf2.coefficients`) with step ratio (1 − γ)/γ:
(2 − γ) m_{n+1} − m_{n+γ}/γ + (1 − γ)² m_n/γ = (1 − γ)Δt (F_c − K_c c)_{n+1}.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from .bdf2 import coefficients

GAMMA = 2.0 - math.sqrt(2.0)
#: the weight of the diffusion row in both stages' step matrix, per unit Δt
WEIGHT = 1.0 - 1.0 / math.sqrt(2.0)


@dataclass(frozen=True)
class TRBDF2:
    """Second order, L-stable, one step in two stages sharing one factor."""

    name: str = "tr-bdf2"
    theta: float = 0.5            # the first stage is a trapezoidal (θ = ½) step
    history: int = 1
    order: float = 2.0

    def step(self, ops, past, t1: float, k: int):
        t0, y0 = past[-1]
        dt = ops.canonical(t1 - t0)
        tg = t0 + GAMMA * dt
        wd = WEIGHT * dt
        build = lambda: ops.step_matrix(1.0, 1.0, wd)
        key = ("tr-bdf2", dt)
        fs_g, fc_g = ops.loads(tg)
        _, fc0 = ops.loads(t0)
        rhs_c = ops.content((1.0, y0)) - wd * ops.diffusion_of(y0) + wd * (fc_g + fc0)
        yg = ops.solve(key, build, fs_g, rhs_c, tg, w_diffusion=wd, size=dt, guess=y0)
        a0, a1, a2 = coefficients((1.0 - GAMMA) / GAMMA)       # a0 = 2 − γ
        fs1, fc1 = ops.loads(t1)
        rhs_c = ops.content((a1 / a0, yg), (-a2 / a0, y0)) + wd * fc1
        return ops.solve(key, build, fs1, rhs_c, t1, w_diffusion=wd, size=dt, guess=yg)
