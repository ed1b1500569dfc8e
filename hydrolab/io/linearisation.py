"""How far a scene leaves the linear theory: its linearisation measures, before a run (from
the data) and after it (from the states), read against the validity map.

The measures are max|c|/c0 (the logarithm's linearisation) and max|ε_v| (the small-strain
kinematics); :func:`hydrolab.post.validity.estimate` turns them into the linear model's
estimated difference from rung 1 of the model ladder.  Above :data:`WARN_ABOVE` a scene that
runs the linear model is warned (:class:`LinearisationWarning`) and told which rung serves.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..problem.ladder import ExcessContent
from ..problem.timefunctions import bounds
from ..post.validity import estimate

WARN_ABOVE = 0.05
RUNG1 = "log-small-strain"


@dataclass(frozen=True)
class Measures:
    """max|c|/c0, max|ε_v|, how they were found ("before": from the data; "after": from the
    states), and the estimate read from the map with the family it came from."""

    c_ratio: float
    ev: float
    when: str
    error: float
    family: str

    def __str__(self) -> str:
        how = "estimated from the loads" if self.when == "before" else "over the run"
        return (f"linearisation {self.when} the run ({how}): max|c|/c0 = {self.c_ratio:.3g}, "
                f"max|ε_v| = {self.ev:.3g}; the linear model's estimated difference from rung 1 "
                f"({RUNG1}): {self.error:.1%} (read from the validity map's {self.family} family)")


def _measured(problem, c_ratio: float, ev: float, when: str) -> Measures:
    """The measures and their estimate; the volume strain the concentration alone would cause,
    RT max|c|/M (M the case's modulus), is not read as a mechanical load."""
    m = problem.material
    modulus, _ = problem.case.continuum_modulus(m)
    error, family = estimate(c_ratio, ev, m.RT * c_ratio * m.c0 / modulus, problem.mesh.dim)
    return Measures(float(c_ratio), float(ev), when, error, family)


def before(problem) -> Measures:
    """From the data: the largest |c| prescribed or given initially, and the volume strain
    a drained body would take under it and the largest traction, (RT max|c| + max|t|)/M, M the
    modulus of the constitutive case (λ+2μ in 1D, λ+μ plane strain, K plane stress)."""
    m = problem.material
    values = [abs(v) for d in problem.dirichlet if d.field == "c" for v in (bounds(d.value) or ())]
    values.append(float(np.abs(problem.initial_concentration()).max()))
    traction = [abs(v) for t in problem.tractions for comp in t.components()
                for v in (bounds(comp) or ())]
    c_max = max(values)
    modulus, _ = problem.case.continuum_modulus(m)
    ev = (m.RT * c_max + max(traction, default=0.0)) / modulus
    return _measured(problem, c_max / m.c0, ev, "before")


class Tracker:
    """max|c| and max|ε_v| at the quadrature points over the states it is shown."""

    def __init__(self, problem):
        self.problem, self.excess = problem, ExcessContent(problem)
        self.c_max = self.ev_max = 0.0

    def see(self, y: np.ndarray) -> None:
        c_q, ev_q = self.excess.at_points(y)
        self.c_max = max(self.c_max, float(np.abs(c_q).max()))
        self.ev_max = max(self.ev_max, float(np.abs(ev_q).max()))

    def after(self) -> Measures:
        return _measured(self.problem, self.c_max / self.problem.material.c0, self.ev_max, "after")


def advice(problem, measures: Measures) -> str | None:
    """What to tell a user whose ``problem`` runs the linear model with an estimate above
    :data:`WARN_ABOVE`, or None."""
    if problem.model == "linear" and measures.error > WARN_ABOVE:
        return (f"the linear model's estimated difference from rung 1 is {measures.error:.1%} "
                f"(above {WARN_ABOVE:.0%}, {measures.when} the run): model = {RUNG1!r} (rung 1, "
                "the logarithmic potential at small strain) would serve")
    return None
