"""Pre-flight: the size of the work (runs × steps × unknowns) is estimated before anything is
built, printed with its time and memory, and work estimated above the limit the scenes page states
(one hour of one core) is refused unless forced; a sweep's store too large for the memory is
refused before it is made."""

import pytest

from hydrolab import cli
from hydrolab.course.examples import SCENES
from hydrolab.errors import InputError
from hydrolab.io import Scene, workload

SHIPPED = sorted(SCENES.glob("*.toml"))


def _scene_with(tmp_path, name="example2_reduced_1d", **replace):
    text = (SCENES / f"{name}.toml").read_text()
    for old, new in replace.items():
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / "s.toml"
    path.write_text(text)
    return path


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_the_counts_are_the_built_problems_own(path):
    """Steps and unknowns counted from the numbers alone equal those of the built scene (a
    quarter disc's n × n cells once counted as one cell)."""
    scene = Scene.from_toml(path)
    steps, unknowns = workload.count(scene.data)
    p = scene.problem
    assert steps == scene.times().size - 1
    assert unknowns == p.mesh.n_nodes * (p.mesh.dim + 1)


def test_the_limit_is_the_one_the_scenes_and_sweeps_pages_state():
    from pages import flat
    assert "above **one hour of one core** is refused unless `--force`" in flat("scenes")
    assert "sweep estimated above one hour of one core is refused unless `--force`" in flat("sweeps")
    assert workload.LIMIT_SECONDS == 3600.0
    assert workload.duration(workload.LIMIT_SECONDS) == "60 min"


def test_a_run_above_the_limit_is_refused_before_any_work(tmp_path, capsys):
    path = _scene_with(tmp_path, **{"n_steps = 40": "n_steps = 100000000"})
    path.write_text(path.read_text() + "\n[output]\nevery = 1000000\n")
    out = tmp_path / "out"
    assert cli.main(["run", str(path), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    data = Scene.from_toml(SCENES / "example2_reduced_1d.toml").data
    data["time"]["n_steps"] = 10**8
    hours = workload.duration(workload.seconds(data))
    assert hours.endswith(" h") and float(hours[:-2]) > 1
    assert f"{path}: estimated {hours} of one core, above the limit of 60 min" in err
    assert "--force" in err and not out.exists()


def test_force_lifts_the_limit_and_nothing_else():
    data = Scene.from_toml(SCENES / "example2_reduced_1d.toml").data
    data["time"]["n_steps"] = 10_000_000
    assert workload.seconds(data) > workload.LIMIT_SECONDS
    with pytest.raises(InputError, match="above the limit of 60 min"):
        Scene(data, "big", time_limit=workload.LIMIT_SECONDS)
    assert Scene(data, "big", time_limit=None).times().size == 10_000_001


def test_the_estimate_is_printed_before_the_run(tmp_path, capsys):
    assert cli.main(["run", str(SCENES / "example2_reduced_1d.toml"), "--out", str(tmp_path),
                     "--quiet"]) == 0
    first = capsys.readouterr().out.splitlines()[0]
    assert first.startswith("example2_reduced_1d: 40 steps × 10 unknowns, estimated ")
    assert first.endswith(" GiB") and "of one core" in first


def _sweep_file(tmp_path, n_el: int, n_steps: int, store="runs.zarr"):
    path = tmp_path / "sweep.toml"
    path.write_text(f'scene = "{SCENES / "gallery_terzaghi_1d.toml"}"\nstore = "{store}"\n'
                    f'[[parameter]]\npath = "geometry.n_el"\nvalues = {list(range(8, 8 + n_el))}\n'
                    f'[[parameter]]\npath = "time.n_steps"\nrange = {{start = 100, stop = 200, num = {n_steps}}}\n'
                    '[[output]]\nkind = "final"\nprobe = "base"\n')
    return path


def test_a_sweep_of_ten_million_points_is_refused_at_once(tmp_path, capsys):
    """10⁷ points (10³ meshes × 10⁴ step counts): refused before the store or any point is
    made, with its size and estimate (before: minutes of silence, then an empty error)."""
    pytest.importorskip("zarr")
    path = _sweep_file(tmp_path, 1000, 10_000)
    assert cli.main(["sweep", str(path), "--workers", "0", "--quiet"]) == 2
    out, err = capsys.readouterr()
    assert f"{path}: 10000000 points, estimated" in out
    assert "above the limit of 60 min" in err and "--force" in err
    assert not (tmp_path / "runs.zarr").exists()


def test_a_store_larger_than_the_memory_is_refused_forced_or_not(tmp_path, capsys, monkeypatch):
    pytest.importorskip("zarr")
    from hydrolab.io import memory
    monkeypatch.setattr(memory, "available", lambda: 4.0 * memory.GIB)
    path = _sweep_file(tmp_path, 1000, 10_000)
    assert cli.main(["sweep", str(path), "--workers", "0", "--quiet", "--force"]) == 2
    err = capsys.readouterr().err
    assert "the store of 10000000 points needs about 22.7 GiB and 4 GiB are available" in err
    assert not (tmp_path / "runs.zarr").exists()


def test_the_store_estimate_is_the_made_stores_size(tmp_path):
    """The bytes counted for a store are those of its dataset made in full (×2 for Zarr's
    encoded copy), for a sweep small enough to make."""
    pytest.importorskip("zarr")
    import hydrolab.sweep as sweeps
    from hydrolab.sweep import preflight
    from hydrolab.sweep.store import _template
    sweep = sweeps.from_toml(_sweep_file(tmp_path, 3, 4))
    ds = _template(sweep, None, "0")
    made = sum(v.nbytes for v in ds.data_vars.values())
    assert preflight.store_bytes(sweep, 1) == pytest.approx(2 * made, rel=1e-12)


def test_an_empty_memory_error_still_says_what_happened(tmp_path, capsys, monkeypatch):
    """A MemoryError raised without a message (NumPy's own) is one line that says so."""
    import hydrolab.io as io

    def out_of_memory(*args, **kw):
        raise MemoryError()
    monkeypatch.setattr(io, "run", out_of_memory)
    assert cli.main(["run", str(SCENES / "example2_reduced_1d.toml"), "--out", str(tmp_path),
                     "--quiet"]) == 1
    err = capsys.readouterr().err
    assert err.startswith("hydrolab: error: out of memory while running") and err.count("\n") == 1
