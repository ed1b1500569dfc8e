"""Results files keep any number of time levels: a run keeping 10⁴ levels is written (before,
HDF5 failed past a few thousand datasets on a write-only file and the whole run was lost), reads
back level by level, and writing it needs no memory that grows with the levels kept beyond
the arrays themselves."""
import tracemalloc

import meshio
import numpy as np

from hydrolab.io import Result, write_results, xdmf

LEVELS = 10_000


def _line_result(levels: int, n: int = 5) -> Result:
    """A 5-node line with ``levels`` time levels of distinct values (each level readable
    back by its own numbers)."""
    rng = np.random.default_rng(levels)
    nodes = np.linspace(0.0, 2e-3, n)[:, None]
    times = np.linspace(0.0, 1e5, levels)
    u, c = rng.random((levels, n)), rng.random((levels, n))
    return Result("long", "line2", times, nodes, np.c_[np.arange(n - 1), np.arange(1, n)],
                  u, c, ("top",), nodes[-1:], u[:, -1:], c[:, -1:], 0.0)


def test_a_result_of_ten_thousand_levels_is_published_and_reads_back(tmp_path):
    r = _line_result(LEVELS)
    write_results(r, tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["long.h5", "long.npz", "long.xdmf"]
    with meshio.xdmf.TimeSeriesReader(str(tmp_path / "long.xdmf")) as reader:
        points, cells = reader.read_points_cells()
        assert reader.num_steps == LEVELS
        assert np.array_equal(points[:, 0], r.nodes[:, 0]) and np.array_equal(cells[0].data, r.cells)
        for k in (0, 2999, 3000, 5000, LEVELS - 1):
            t, data, _ = reader.read_data(k)
            assert t == r.times[k]
            assert np.array_equal(data["c"], r.c[k]) and np.array_equal(data["u"][:, 0], r.u[k])
            assert not data["u"][:, 1:].any()                         # padded to 3 components


def _peak_bytes(levels: int, folder) -> int:
    """Peak Python memory (tracemalloc) while writing ``levels`` levels, the arrays made before."""
    r = _line_result(levels)
    tracemalloc.start()
    try:
        xdmf.write(folder, "m", r.nodes, r.cells, "line", r.times, {"c": r.c, "u": r.u})
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def test_writing_is_streamed_its_memory_does_not_grow_with_the_levels(tmp_path):
    """From 500 to 4000 levels the peak may grow by no more than a few per-level objects kept
    at once: 100 kB (an XML tree of the series, the old way, grew by ~10 MB)."""
    small = _peak_bytes(500, tmp_path)
    large = _peak_bytes(4000, tmp_path)
    assert large - small < 100_000, (small, large)
