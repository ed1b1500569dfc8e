"""Results of a run: the kept time levels as arrays, written as an ``.npz`` and an XDMF time
series (ParaView), each atomically (:func:`hydrolab.io.atomic.write_atomic`).

Keys of the ``.npz``: ``times`` (nt,) s; ``nodes`` (n_nodes, dim) m; ``cells`` (n_el, nen);
``u`` (nt, n_nodes) or (nt, n_nodes, 2) m; ``c`` (nt, n_nodes) mol/m³; ``probe_names``
(n_p,); ``probe_points`` (n_p, dim) m; ``probe_c`` (nt, n_p) mol/m³; ``probe_u`` (nt, n_p)
or (nt, n_p, 2) m; ``scene`` the scene name; ``element`` the element name.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..fem.elements import ELEMENTS
from .atomic import write_atomic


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
    return write_atomic(path, write)


def write_xdmf(result: Result, path) -> Path:
    """Write an XDMF time series (XML data, one file) that ParaView opens, atomically.

    Point data: ``c`` (mol/m³) and ``u`` (m, padded to 3 components for ParaView).
    """
    import meshio
    points = np.pad(result.nodes, ((0, 0), (0, 3 - result.nodes.shape[1])))
    cells = [(ELEMENTS[result.element].meshio, result.cells)]

    def write(tmp: Path):
        with meshio.xdmf.TimeSeriesWriter(str(tmp), data_format="XML") as w:
            w.write_points_cells(points, cells)
            for k, t in enumerate(result.times):
                u = result.u[k].reshape(result.nodes.shape[0], -1)
                w.write_data(float(t), point_data={"c": result.c[k],
                                                   "u": np.pad(u, ((0, 0), (0, 3 - u.shape[1])))})
    return write_atomic(path, write)
