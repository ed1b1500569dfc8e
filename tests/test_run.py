"""Running scenes: results files (npz keys, XDMF + HDF5 read back by meshio), atomic writes,
the CLI."""
import meshio
import numpy as np
import pytest

from hydrolab import cli
from hydrolab.io import run, write_npz, write_xdmf
from hydrolab.course.examples import SCENES, load

pytestmark = pytest.mark.xdist_group("test_run")  # one worker: module set-ups made once


@pytest.fixture(scope="module")
def result():
    return run(load("example2_reduced_1d")), run(load("example3_traction"))


def test_npz_has_the_documented_keys(result, tmp_path):
    r = result[1]
    path = write_npz(r, tmp_path / "r.npz")
    with np.load(path) as z:
        assert set(z.files) == {"times", "nodes", "cells", "u", "c", "probe_names", "probe_points",
                                "probe_u", "probe_c", "scene", "element"}
        assert z["u"].shape == (r.times.size, r.nodes.shape[0], 2)
        assert np.array_equal(z["c"], r.c) and list(z["probe_names"]) == ["S1", "S2", "S3"]
    assert [p.name for p in tmp_path.iterdir()] == ["r.npz"]          # no temporary left


@pytest.mark.parametrize("which", [0, 1])
def test_xdmf_reads_back_equal_to_the_result(result, tmp_path, which):
    r = result[which]
    path = write_xdmf(r, tmp_path / "r.xdmf")
    with meshio.xdmf.TimeSeriesReader(str(path)) as reader:
        points, cells = reader.read_points_cells()
        assert np.allclose(points[:, :r.nodes.shape[1]], r.nodes, rtol=0, atol=0)
        assert reader.num_steps == r.times.size
        for k in (0, r.times.size // 2, r.times.size - 1):
            t, point_data, _ = reader.read_data(k)
            assert t == r.times[k]                                     # written with repr
            assert np.array_equal(point_data["c"], r.c[k])
            u = point_data["u"][:, :r.u[k].reshape(r.nodes.shape[0], -1).shape[1]]
            assert np.array_equal(u, r.u[k].reshape(r.nodes.shape[0], -1))
        assert [b.type for b in cells] == [{"line2": "line", "q4": "quad"}[r.element]]
        assert np.array_equal(cells[0].data, r.cells)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.h5", "r.xdmf"]   # data in HDF5


def test_interrupted_write_leaves_nothing(result, tmp_path):
    class Boom(Exception):
        pass
    from hydrolab.io import write_atomic

    def failing(tmp):
        tmp.write_text("half")
        raise Boom
    with pytest.raises(Boom):
        write_atomic(tmp_path / "x.npz", failing)
    assert list(tmp_path.iterdir()) == []


def test_cli_run_writes_its_files_and_nothing_else(tmp_path, capsys):
    assert cli.main(["run", str(SCENES / "example2_reduced_1d.toml"), "--out", str(tmp_path),
                     "--quiet"]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["example2_reduced_1d.h5",
                                                         "example2_reduced_1d.npz",
                                                         "example2_reduced_1d.xdmf"]
    assert "41 time levels" in capsys.readouterr().out


def test_cli_reports_a_bad_scene(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text((SCENES / "example2_reduced_1d.toml").read_text().replace("n_el = 4", "n_el = -4"))
    assert cli.main(["run", str(bad), "--out", str(tmp_path), "--quiet"]) == 2
    assert "geometry.n_el: -4 is out of range" in capsys.readouterr().err
    assert not (tmp_path / "example2_reduced_1d.npz").exists()


def test_an_axisymmetric_scene_runs_through_the_command_line(tmp_path, capsys):
    """Cryer's sphere end to end: the run's linearisation measures (built after the run from
    the volume strain, hoop strain included) are printed and the files written."""
    assert cli.main(["run", str(SCENES / "gallery_cryer.toml"), "--out", str(tmp_path), "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "gallery_cryer: linearisation after the run" in out
    assert sorted(p.name for p in tmp_path.iterdir() if not p.name.startswith(".")) == [
        "gallery_cryer.h5", "gallery_cryer.npz", "gallery_cryer.xdmf"]
