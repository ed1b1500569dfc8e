"""Size and time of a run's results files at scale: XDMF with its data in HDF5 (what hydrolab
writes) against XDMF with the data inline as XML text (meshio's ``data_format="XML"``).

A synthetic Q4 result of ``--unknowns`` unknowns (3 per node: u_x, u_y, c) and ``--levels``
kept time levels is written both ways, then read back with meshio; the figures are printed
(no timed assertions).  Run:  ``.venv/bin/python benchmarks/results_files.py``.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from hydrolab.io import Result, write_xdmf
from hydrolab.mesh import rectangle


def synthetic(unknowns: int, levels: int) -> Result:
    """A Q4 plate with about ``unknowns`` unknowns and smooth fields at ``levels`` times."""
    n = max(int(round(np.sqrt(unknowns / 3))) - 1, 1)
    mesh = rectangle(1e-3, 1e-3, n, n, "q4")
    x, y = mesh.nodes.T
    times = np.linspace(0, 1e4, levels)
    c = np.array([100 * np.sin(np.pi * x / 1e-3) * np.exp(-t / 5e3) * (1 + y) for t in times])
    u = np.stack([c * 1e-9, -c * 2e-9], axis=-1)
    return Result("plate", "q4", times, mesh.nodes, mesh.cells, u, c, (), np.zeros((0, 2)),
                  np.zeros((levels, 0, 2)), np.zeros((levels, 0)), 0.0)


def size(paths) -> float:
    return sum(Path(p).stat().st_size for p in paths) / 2**20


def inline_xml(result: Result, path: Path) -> list[Path]:
    import meshio
    with meshio.xdmf.TimeSeriesWriter(path, data_format="XML") as w:
        w.write_points_cells(np.pad(result.nodes, ((0, 0), (0, 1))), [("quad", result.cells)])
        for k, t in enumerate(result.times):
            w.write_data(float(t), point_data={"c": result.c[k],
                                               "u": np.pad(result.u[k], ((0, 0), (0, 1)))})
    return [path]


def read_back(path: Path) -> float:
    """Seconds to read every time level with meshio; checks the last level's c."""
    import meshio
    start = time.perf_counter()
    with meshio.xdmf.TimeSeriesReader(path) as r:
        r.read_points_cells()
        for k in range(r.num_steps):
            _, data, _ = r.read_data(k)
    return time.perf_counter() - start, data["c"]


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--unknowns", type=int, default=10**6)
    p.add_argument("--levels", type=int, default=5)
    a = p.parse_args(argv)
    result = synthetic(a.unknowns, a.levels)
    n_unknowns = 3 * result.nodes.shape[0]
    print(f"{n_unknowns} unknowns ({result.nodes.shape[0]} nodes, {result.cells.shape[0]} Q4 "
          f"cells), {a.levels} time levels; raw float64 data "
          f"{result.c.nbytes * 4 / 2**20:.1f} MiB (u padded to 3 components, c)")
    print("| format | files (MiB) | write (s) | read with meshio (s) |")
    print("|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for label, write in (("XDMF + HDF5 (hydrolab)", None), ("XDMF, inline XML", inline_xml)):
            folder = Path(tmp) / label.split()[1].strip(",")
            folder.mkdir()
            start = time.perf_counter()
            if write is None:
                write_xdmf(result, folder / "plate.xdmf")
                paths = [folder / "plate.xdmf", folder / "plate.h5"]
            else:
                paths = write(result, folder / "plate.xdmf")
            wrote = time.perf_counter() - start
            read, c_last = read_back(folder / "plate.xdmf")
            assert np.array_equal(c_last, result.c[-1]) or np.allclose(c_last, result.c[-1],
                                                                      rtol=1e-15, atol=0)
            print(f"| {label} | {size(paths):.1f} | {wrote:.2f} | {read:.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
