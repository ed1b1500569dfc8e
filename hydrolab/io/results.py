"""Results of a run: the kept time levels as arrays, written as an ``.npz`` and an XDMF time
series with its data in HDF5 (ParaView), published together (:mod:`hydrolab.io.outputs`).

Keys of the ``.npz``: ``times`` (nt,) s; ``nodes`` (n_nodes, dim) m; ``cells`` (n_el, nen);
``u`` (nt, n_nodes) or (nt, n_nodes, 2) m; ``c`` (nt, n_nodes) mol/m³; ``probe_names``
(n_p,); ``probe_points`` (n_p, dim) m; ``probe_c`` (nt, n_p) mol/m³; ``probe_u`` (nt, n_p)
or (nt, n_p, 2) m; ``scene`` the scene name; ``element`` the element name; with rigid
plates, ``plate_names`` (n_pl,) (their boundaries), ``plate_u`` (nt, n_pl) m, each plate's
displacement, and ``plate_force`` (nt, n_pl), the resultant each exerts, recovered from the
state (N per m of thickness in 2D, N in axisymmetry, Pa in 1D).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..fem.elements import ELEMENTS
from . import xdmf
from .atomic import write_atomic
from .outputs import check_name, publish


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
    linearisation: tuple = ()       # Measures before and after the run (not written)
    plate_names: tuple = ()
    plate_u: np.ndarray | None = None          # (nt, n_pl), with plates
    plate_force: np.ndarray | None = None

    def probe(self, name: str, field: str = "c") -> np.ndarray:
        """Time series of ``field`` ("c", "u") at the named probe: (nt,) or (nt, 2)."""
        k = self.probe_names.index(name)
        return (self.probe_c if field == "c" else self.probe_u)[:, k]


def _save_npz(result: Result, path: Path) -> None:
    arrays = dict(times=result.times, nodes=result.nodes, cells=result.cells, u=result.u,
                  c=result.c, probe_names=np.array(result.probe_names, dtype=str),
                  probe_points=result.probe_points, probe_u=result.probe_u,
                  probe_c=result.probe_c, scene=np.array(result.scene),
                  element=np.array(result.element))
    if result.plate_names:
        arrays.update(plate_names=np.array(result.plate_names, dtype=str),
                      plate_u=result.plate_u, plate_force=result.plate_force)
    with Path(path).open("wb") as f:
        np.savez_compressed(f, **arrays)


def _save_xdmf(result: Result, directory: Path, name: str) -> None:
    u = result.u.reshape(result.times.size, result.nodes.shape[0], -1)
    xdmf.write(directory, name, result.nodes, result.cells, ELEMENTS[result.element].meshio,
               result.times, {"c": result.c, "u": u})


def result_names(name: str) -> tuple[str, str, str]:
    """The files one result is published as: NAME.npz, NAME.xdmf, NAME.h5."""
    return f"{name}.npz", f"{name}.xdmf", f"{name}.h5"


def result_files(result: Result, name: str) -> dict:
    """The writers of one result, {file name: write(path)}: ``NAME.npz``, and ``NAME.xdmf``
    with its ``NAME.h5`` (written together, the XML refers to the HDF5 file by name)."""
    def xdmf_pair(path: Path):
        _save_xdmf(result, path.parent, name)
    npz, xdmf, h5 = result_names(name)
    return {npz: lambda path: _save_npz(result, path), xdmf: xdmf_pair, h5: lambda path: None}


def write_results(result: Result, out, name: str | None = None) -> list[Path]:
    """Publish the result's files into the folder ``out`` as one unit (:func:`publish`):
    ``NAME.npz``, ``NAME.xdmf`` and ``NAME.h5`` (NAME the scene's name by default)."""
    name = check_name(name or result.scene)
    return publish(out, name, result_files(result, name))


def write_npz(result: Result, path) -> Path:
    """Write the result's arrays (keys in the module docstring) to ``path``, atomically."""
    return write_atomic(path, lambda tmp: _save_npz(result, tmp))


def write_xdmf(result: Result, path) -> Path:
    """Write ``path`` (NAME.xdmf) and NAME.h5 beside it as one unit: an XDMF time series
    with its data in HDF5, which ParaView opens.  Point data: ``c`` (mol/m³) and ``u`` (m,
    padded to 3 components)."""
    path = Path(path)
    name = check_name(path.stem)
    files = result_files(result, name)
    del files[f"{name}.npz"]
    publish(path.parent, name, files)
    return path
