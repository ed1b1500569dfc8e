"""Running a scene and writing its results: an ``.npz`` and an XDMF time series.

Both files are written under a temporary name in the target folder and then renamed, so an
interrupted run leaves no half-written file.

Keys of the ``.npz``: ``times`` (nt,) s; ``nodes`` (n_nodes, dim) m; ``cells`` (n_el, nen);
``u`` (nt, n_nodes) or (nt, n_nodes, 2) m; ``c`` (nt, n_nodes) mol/m³; ``probe_names``
(n_p,); ``probe_points`` (n_p, dim) m; ``probe_c`` (nt, n_p) mol/m³; ``probe_u`` (nt, n_p)
or (nt, n_p, 2) m; ``scene`` the scene name; ``element`` the element name.
"""
from __future__ import annotations

import os
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .probes import interpolate, interpolate_line
from .scene import Scene
from .timestepping import integrate

_MESHIO_TYPES = {"line2": "line", "line3": "line3", "q4": "quad", "q9": "quad9",
                 "t3": "triangle", "t6": "triangle6"}


@dataclass(frozen=True)
class Result:
    """The kept time levels of a run; arrays as in the module docstring."""

    scene: str
    element: str
    times: np.ndarray
    nodes: np.ndarray
    cells: np.ndarray
    u: np.ndarray
    c: np.ndarray
    probe_names: tuple
    probe_points: np.ndarray
    probe_u: np.ndarray
    probe_c: np.ndarray
    wall_time: float

    def probe(self, name: str, field: str = "c") -> np.ndarray:
        """Time series of ``field`` ("c", "u") at the named probe: (nt,) or (nt, 2)."""
        k = self.probe_names.index(name)
        return (self.probe_c if field == "c" else self.probe_u)[:, k]


def _at_probes(problem, state, points):
    if len(points) == 0:
        return np.zeros((0,) + state.u.shape[1:]), np.zeros(0)
    if problem.mesh.dim == 1:
        f = lambda v: interpolate_line(problem.mesh, problem.element, v, points[:, 0])
        return f(state.u), f(state.c)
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


def _atomic(path: Path, write) -> Path:
    """Call ``write(tmp_path)`` for a temporary file beside ``path``, then rename it."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=path.suffix)
    os.close(fd)
    try:
        write(Path(tmp))
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    return path


def write_npz(result: Result, path) -> Path:
    """Write the result's arrays (keys in the module docstring) atomically."""
    arrays = dict(times=result.times, nodes=result.nodes, cells=result.cells, u=result.u,
                  c=result.c, probe_names=np.array(result.probe_names, dtype=str),
                  probe_points=result.probe_points, probe_u=result.probe_u,
                  probe_c=result.probe_c, scene=np.array(result.scene),
                  element=np.array(result.element))

    def write(tmp: Path):
        with tmp.open("wb") as f:
            np.savez_compressed(f, **arrays)
    return _atomic(Path(path), write)


def write_xdmf(result: Result, path) -> Path:
    """Write an XDMF time series (XML data, one file) that ParaView opens, atomically.

    Point data: ``c`` (mol/m³) and ``u`` (m, padded to 3 components for ParaView).
    """
    import meshio
    points = np.pad(result.nodes, ((0, 0), (0, 3 - result.nodes.shape[1])))
    cells = [(_MESHIO_TYPES[result.element], result.cells)]

    def write(tmp: Path):
        with meshio.xdmf.TimeSeriesWriter(str(tmp), data_format="XML") as w:
            w.write_points_cells(points, cells)
            for k, t in enumerate(result.times):
                u = result.u[k].reshape(result.nodes.shape[0], -1)
                w.write_data(float(t), point_data={"c": result.c[k],
                                                   "u": np.pad(u, ((0, 0), (0, 3 - u.shape[1])))})
    return _atomic(Path(path), write)
