"""Nothing lost, part 2: inputs and folders that used to lose or overwrite a user's files or
end in a traceback, each refused before any work with the parameter, its value and what is
allowed."""
import pytest

from hydrolab import cli
from hydrolab.course.examples import SCENES
from hydrolab.errors import InputError


def test_a_scene_in_latin1_is_refused_naming_the_file(tmp_path, capsys):
    path = tmp_path / "latin.toml"
    text = (SCENES / "example2_reduced_1d.toml").read_text().replace(
        'description = "', 'description = "Schwellung der Gelschicht, Größe ')
    path.write_bytes(text.encode("latin-1"))
    assert cli.main(["run", str(path), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert f"{path}: not UTF-8 text" in err and "Traceback" not in err


@pytest.mark.parametrize("value", ["2", True, float("nan"), 0.5])
def test_a_grading_ratio_that_is_not_a_number_at_least_one_is_refused(value):
    from hydrolab.mesh import rectangle
    with pytest.raises(InputError, match=r"grading.left = .* is out of range: allowed a finite number >= 1"):
        rectangle(1.0, 1.0, 4, 4, grading={"left": value})


def test_a_scene_grading_given_as_a_string_is_refused(tmp_path, capsys):
    text = (SCENES / "example3_traction.toml").read_text()
    assert "[geometry]" in text
    path = tmp_path / "s.toml"
    path.write_text(text.replace("[geometry]\n", '[geometry]\ngrading = { left = "2" }\n', 1))
    assert cli.main(["run", str(path), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    assert "grading.left = '2' is out of range" in capsys.readouterr().err


@pytest.mark.parametrize("workers", ["-1", "two"])
def test_sweep_workers_out_of_range_is_refused(workers, capsys):
    with pytest.raises(SystemExit) as exit_:
        cli.main(["sweep", "any.toml", "--workers", workers])
    assert exit_.value.code == 2
    assert f"--workers {workers!r}: allowed an integer >= 0" in capsys.readouterr().err


class _Sweep:
    def __init__(self, store):
        self.store = str(store)


@pytest.mark.parametrize("kind", ["file", "folder", "symlink"])
def test_a_sweep_store_in_the_way_is_refused_and_left_whole(tmp_path, kind):
    pytest.importorskip("zarr")
    from hydrolab.sweep.store import Store
    store = tmp_path / "results"
    if kind == "file":
        store.write_text("my thesis")
    elif kind == "folder":
        store.mkdir()
        (store / "chapter1.tex").write_text("my thesis")
    else:
        (tmp_path / "elsewhere").mkdir()
        store.symlink_to(tmp_path / "elsewhere")
    words = {"file": "exists and is a file", "folder": "a folder of 1 entries that is not a sweep store",
             "symlink": "a symbolic link"}[kind]
    with pytest.raises(InputError, match=f"store = {store}: {words}"):
        Store(_Sweep(store), None, "0")
    if kind == "file":
        assert store.read_text() == "my thesis"
    elif kind == "folder":
        assert [p.name for p in store.iterdir()] == ["chapter1.tex"]
    else:
        assert list((tmp_path / "elsewhere").iterdir()) == []


def test_a_link_planted_as_the_lock_is_refused_and_its_target_left_whole(tmp_path, capsys):
    out, target = tmp_path / "out", tmp_path / "precious.txt"
    out.mkdir()
    target.write_text("not hydrolab's")
    (out / ".example2_reduced_1d.lock").symlink_to(target)
    assert cli.main(["run", str(SCENES / "example2_reduced_1d.toml"), "--out", str(out), "--quiet"]) == 2
    assert "a symbolic link where a run keeps its lock" in capsys.readouterr().err
    assert target.read_text() == "not hydrolab's"
    assert sorted(p.name for p in out.iterdir()) == [".example2_reduced_1d.lock"]   # nothing written


def test_a_folder_in_a_result_files_place_is_refused_before_the_run(tmp_path, capsys):
    """NAME.h5 taken by a folder: refused before computing, the previous set whole (before,
    the .npz and .xdmf were replaced and the third rename failed: a mixed set)."""
    scene = SCENES / "example2_reduced_1d.toml"
    out = tmp_path / "out"
    assert cli.main(["run", str(scene), "--out", str(out), "--quiet"]) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}
    (out / "example2_reduced_1d.h5").unlink()
    (out / "example2_reduced_1d.h5").mkdir()
    assert cli.main(["run", str(scene), "--out", str(out), "--quiet"]) == 2
    assert "example2_reduced_1d.h5: a folder where a result file goes" in capsys.readouterr().err
    for name in ("example2_reduced_1d.npz", "example2_reduced_1d.xdmf"):
        assert (out / name).read_bytes() == before[name]


def test_publish_itself_checks_every_target_before_the_first_rename(tmp_path):
    from hydrolab.io.outputs import publish
    (tmp_path / "b.txt").mkdir()
    (tmp_path / "a.txt").write_text("old")
    with pytest.raises(InputError, match="b.txt: a folder where a result file goes"):
        publish(tmp_path, "x", {"a.txt": lambda p: p.write_text("new"), "b.txt": lambda p: p.write_text("new")})
    assert (tmp_path / "a.txt").read_text() == "old"


SWEEP = """
scene = "{scene}"
store = "{store}"

[[parameter]]
path = "geometry.n_el"
values = [4, 8]

[[output]]
kind = "final"
probe = "{probe}"
"""


@pytest.mark.parametrize("case", ["probe", "store"])
def test_a_sweep_file_with_a_missing_probe_or_a_store_in_the_way_is_refused_on_load(tmp_path, case, capsys):
    """Before any point runs and before the store is made: an output's probe the scene lacks
    (before: a KeyError traceback and a partial store) and a store folder of something else."""
    pytest.importorskip("zarr")
    scene = SCENES.parent / "scenes" / "gallery_terzaghi_1d.toml"
    store = tmp_path / "results"
    if case == "store":
        store.mkdir()
        (store / "thesis.tex").write_text("x")
    probe = "nowhere" if case == "probe" else "base"
    path = tmp_path / "s.toml"
    path.write_text(SWEEP.format(scene=scene, store=store, probe=probe))
    assert cli.main(["sweep", str(path), "--workers", "0", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert ("output[0].probe: 'nowhere' is out of range" in err) if case == "probe" else \
        ("is not a sweep store" in err)
    assert (not store.exists()) if case == "probe" else [p.name for p in store.iterdir()] == ["thesis.tex"]
