"""Running a scene: integrate it and keep every ``output.every``-th step and the probes."""
from __future__ import annotations

import time
import warnings

import numpy as np

from ..post.plates import plate_displacements, plate_forces
from ..post.probes import evaluate, weights
from ..problem import assemble_system
from ..solve import integrate
from . import linearisation
from .results import Result
from .scene import Scene
from .signals import checkpoint


def _at_probes(located, state):
    if located is None:
        return np.zeros((0,) + state.u.shape[1:]), np.zeros(0)
    return evaluate(located, state.u), evaluate(located, state.c)


class NegativeConcentrationWarning(UserWarning):
    """The total concentration c0 + c fell below zero: the model has no meaning there."""


class _Lowest:
    """The lowest c0 + c of a run, where and when it first went below zero."""

    def __init__(self, problem):
        self.problem, self.first, self.worst = problem, None, None

    def see(self, t: float, c: np.ndarray) -> None:
        total = c + self.problem.material.c0
        k = int(np.argmin(total))
        if total[k] < 0:
            here = (float(t), k, float(total[k]))
            self.first = self.first or here
            self.worst = here if self.worst is None or here[2] < self.worst[2] else self.worst

    def warn(self, name: str) -> None:
        if self.first is None:
            return
        at = lambda k: ", ".join(f"{v:.4g}" for v in self.problem.mesh.nodes[k])
        (t1, k1, v1), (t2, k2, v2) = self.first, self.worst
        warnings.warn(f"{name}: the total concentration c0 + c falls below zero, where the model "
                      f"has no meaning: first at t = {t1:.4g} s at node {k1} (x = {at(k1)} m), "
                      f"{v1:.4g} mol/m³; lowest {v2:.4g} mol/m³ at t = {t2:.4g} s, node {k2} "
                      f"(x = {at(k2)} m)", NegativeConcentrationWarning, stacklevel=3)


def run(scene: Scene, progress: bool = False) -> Result:
    """Integrate the scene; keep every ``output.every``-th step and the last one.  Warns
    (:class:`NegativeConcentrationWarning`) when c0 + c goes below zero at any step, saying
    where, when and how far.  The result's ``linearisation`` holds the scene's linearisation
    :class:`~hydrolab.io.linearisation.Measures` before and after the run (``hydrolab run``
    reports them and warns above 5 %)."""
    from tqdm import tqdm
    problem, times = scene.problem, scene.times()
    measures = [linearisation.before(problem)]
    tracker = linearisation.Tracker(problem)
    every = scene.output()["every"]
    probes = scene.probes()
    points = np.array(list(probes.values())).reshape(len(probes), problem.mesh.dim)
    located = weights(problem.mesh, problem.element, points) if len(points) else None
    kept_t, kept_u, kept_c, pu, pc, plate_u, plate_f = [], [], [], [], [], [], []
    system = assemble_system(problem, scene.integrator_options()["capacity"]) if problem.plates else None
    start = time.perf_counter()
    bar = tqdm(total=float(times[-1]), unit="s", desc=scene.name, disable=not progress,
               bar_format="{desc}: {percentage:3.0f}% | t = {n:.4g} of {total:.4g} s "
                          "[{elapsed}<{remaining}]")
    lowest = _Lowest(problem)
    for k, (t, s) in enumerate(integrate(problem, times, **scene.integrator_options())):
        checkpoint()                      # a signal whose exception a finaliser swallowed
        bar.update(float(t) - bar.n)
        lowest.see(t, s.c)
        tracker.see(s.y)
        if k % every == 0 or k == len(times) - 1:
            kept_t.append(t), kept_u.append(s.u), kept_c.append(s.c)
            u_p, c_p = _at_probes(located, s)
            pu.append(u_p), pc.append(c_p)
            if system is not None:
                plate_u.append(plate_displacements(system, s.u))
                plate_f.append(plate_forces(system, s.u, s.c, np.nextafter(t, np.inf)))
    bar.close()
    lowest.warn(scene.name)
    measures.append(tracker.after())
    return Result(scene.name, problem.element.name, np.array(kept_t), problem.mesh.nodes,
                  problem.mesh.cells, np.array(kept_u), np.array(kept_c), tuple(probes),
                  points, np.array(pu), np.array(pc), time.perf_counter() - start,
                  tuple(measures), tuple(pl.boundary for pl in problem.plates),
                  np.array(plate_u).reshape(len(kept_t), -1), np.array(plate_f).reshape(len(kept_t), -1))
