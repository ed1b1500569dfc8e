"""Running a scene: integrate it and keep every ``output.every``-th step and the probes."""
from __future__ import annotations

import time

import numpy as np

from ..post.probes import interpolate
from ..solve import integrate
from .results import Result
from .scene import Scene


def _at_probes(problem, state, points):
    if len(points) == 0:
        return np.zeros((0,) + state.u.shape[1:]), np.zeros(0)
    return (interpolate(problem.mesh, problem.element, state.u, points),
            interpolate(problem.mesh, problem.element, state.c, points))


def run(scene: Scene, progress: bool = False) -> Result:
    """Integrate the scene; keep every ``output.every``-th step and the last one."""
    from tqdm import tqdm
    problem, times = scene.problem, scene.times()
    every = scene.output()["every"]
    probes = scene.probes()
    points = np.array(list(probes.values())).reshape(len(probes), problem.mesh.dim)
    kept_t, kept_u, kept_c, pu, pc = [], [], [], [], []
    start = time.perf_counter()
    bar = tqdm(total=float(times[-1]), unit="s", desc=scene.name, disable=not progress,
               bar_format="{desc}: {percentage:3.0f}% | t = {n:.4g} of {total:.4g} s "
                          "[{elapsed}<{remaining}]")
    for k, (t, s) in enumerate(integrate(problem, times, **scene.integrator_options())):
        bar.update(float(t) - bar.n)
        if k % every == 0 or k == len(times) - 1:
            kept_t.append(t), kept_u.append(s.u), kept_c.append(s.c)
            u_p, c_p = _at_probes(problem, s, points)
            pu.append(u_p), pc.append(c_p)
    bar.close()
    return Result(scene.name, problem.element.name, np.array(kept_t), problem.mesh.nodes,
                  problem.mesh.cells, np.array(kept_u), np.array(kept_c), tuple(probes),
                  points, np.array(pu), np.array(pc), time.perf_counter() - start)
