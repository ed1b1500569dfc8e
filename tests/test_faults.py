"""Faults injected into runs, results and inputs: nothing lost, nothing silent.

Each class of fault is tried at several points: the previous complete results stay whole,
no temporary file remains, and the user reads one line naming the file or key and what to do,
with a conventional exit status.
"""
import copy
import hashlib
import os
import signal
import subprocess
import sys
import textwrap
import tomllib
from pathlib import Path

import numpy as np
import pytest

from hydrolab import Material, cli
from hydrolab.course.examples import SCENES
from hydrolab.io import ResultsLock, Scene, publish, write_atomic
from hydrolab.io.runner import NegativeConcentrationWarning, run

ROOT = Path(__file__).resolve().parent.parent
SCENE = SCENES / "example2_reduced_1d.toml"
NAME = "example2_reduced_1d"
FILES = [f"{NAME}.h5", f"{NAME}.npz", f"{NAME}.xdmf"]


def digest(folder: Path) -> dict:
    """{file name: sha256} of every file in the folder (hidden ones included)."""
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir())}


@pytest.fixture
def previous(tmp_path):
    """An output folder holding the complete results of an earlier run."""
    assert cli.main(["run", str(SCENE), "--out", str(tmp_path), "--quiet"]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == FILES
    return tmp_path, digest(tmp_path)


def scene_data(**time):
    with SCENE.open("rb") as f:
        data = tomllib.load(f)
    data["time"].update(time)
    return data


def write_scene(folder: Path, data: dict, name="scene.toml") -> Path:
    """A scene file from ``data`` (the few TOML forms the scenes use)."""
    def value(v):
        if isinstance(v, dict):
            return "{ " + ", ".join(f"{k} = {value(x)}" for k, x in v.items()) + " }"
        if isinstance(v, str):
            return f'"{v}"'
        if isinstance(v, list):
            return "[" + ", ".join(value(x) for x in v) + "]"
        return repr(v)
    lines = [f"{k} = {value(v)}" for k, v in data.items() if not isinstance(v, (dict, list))]
    for k, v in data.items():
        if isinstance(v, dict):
            lines += [f"[{k}]"] + [f"{a} = {value(b)}" for a, b in v.items()]
        elif isinstance(v, list):
            for item in v:
                lines += [f"[[{k}]]"] + [f"{a} = {value(b)}" for a, b in item.items()]
    path = folder / name
    path.write_text("\n".join(lines) + "\n")
    return path


def child(code: str, *, limit_bytes: int | None = None):
    """Run ``code`` in a fresh Python (the project on its path), with an optional file-size
    limit (SIGXFSZ ignored, so that writes fail with EFBIG as on a full disk)."""
    def limits():
        import resource
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit_bytes, limit_bytes))
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], cwd=ROOT, text=True,
                          capture_output=True, preexec_fn=limits if limit_bytes else None)


# --- 1. the results of a run are published as one unit ------------------------------------

@pytest.mark.parametrize("stage", [f"{NAME}.npz", f"{NAME}.xdmf"])
def test_a_fault_while_writing_leaves_the_previous_results_whole(previous, stage):
    out, before = previous

    def writer(name):
        def write(path):
            if name == stage:
                path.write_bytes(b"half")
                raise OSError(28, "No space left on device")
            path.write_bytes(b"new " + name.encode())
        return write
    with pytest.raises(OSError, match=f"while writing .*{stage}"):
        publish(out, NAME, {f: writer(f) for f in FILES})
    assert digest(out) == before                       # old set whole, no temporary left


SIGNAL_AT = {
    "npz": "hydrolab.io.results._save_npz",
    "xdmf": "hydrolab.io.results._save_xdmf",
    "rename": "os.replace",
}


@pytest.mark.parametrize("sig, status", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
@pytest.mark.parametrize("where", ["npz", "xdmf"])
def test_an_interrupt_while_writing_keeps_the_old_results(previous, sig, status, where):
    """The signal arrives while a file is half written: the run exits with the conventional
    status, one line on stderr, the old results whole and no temporary file."""
    out, before = previous
    target = SIGNAL_AT[where]
    module, attr = target.rsplit(".", 1)
    r = child(f"""
        import os, importlib
        m = importlib.import_module("{module}")
        real = getattr(m, "{attr}")
        def interrupted(*args, **kw):
            real(*args, **kw)
            os.kill(os.getpid(), {int(sig)})
        setattr(m, "{attr}", interrupted)
        from hydrolab import cli
        raise SystemExit(cli.main(["run", "{SCENE}", "--out", "{out}", "--quiet"]))
    """)
    assert r.returncode == status, r.stderr
    assert r.stderr.strip().count("\n") == 0 and "earlier results are unchanged" in r.stderr
    assert "Traceback" not in r.stderr
    assert digest(out) == before


def test_an_interrupt_during_the_renames_is_held_until_the_set_is_complete(previous):
    """SIGINT after the first of the three renames is delivered after the last: the folder
    then holds the complete new set (the run of another boundary value under the same name,
    so that every file differs), never a mixture."""
    out, before = previous
    data = scene_data()
    data["dirichlet"][1]["value"]["increment"] = 30.0
    changed = write_scene(out.parent, data, "changed.toml")
    r = child(f"""
        import os, importlib
        pub = importlib.import_module("hydrolab.io.outputs")
        real, count = os.replace, [0]
        def replace(a, b):
            real(a, b)
            if ".{NAME}.tmp" in str(a):                  # the publishing renames only
                count[0] += 1
                if count[0] == 1:
                    os.kill(os.getpid(), 2)
        pub.os.replace = replace
        from hydrolab import cli
        raise SystemExit(cli.main(["run", "{changed}", "--out", "{out}", "--quiet"]))
    """)
    assert r.returncode == 130, r.stderr
    after = digest(out)
    # the .xdmf describes the same mesh and times (its data are in the .h5): only the npz and
    # the h5 differ, and the XDMF read through meshio must give the npz's numbers
    assert sorted(after) == FILES
    assert all(after[f] != before[f] for f in (f"{NAME}.npz", f"{NAME}.h5")), "a mixed set"
    import meshio
    with meshio.xdmf.TimeSeriesReader(str(out / f"{NAME}.xdmf")) as reader:
        reader.read_points_cells()
        _, data_last, _ = reader.read_data(reader.num_steps - 1)
    assert np.array_equal(data_last["c"], np.load(out / f"{NAME}.npz")["c"][-1])
    assert abs(data_last["c"][-1] - 150.0) < 1e-9                # 5 increments of 30


def test_a_file_size_limit_is_one_line_and_keeps_the_old_results(previous):
    out, before = previous
    r = child(f"""
        from hydrolab import cli
        raise SystemExit(cli.main(["run", "{SCENE}", "--out", "{out}", "--quiet"]))
    """, limit_bytes=20_000)
    assert r.returncode == 1, r.stderr
    assert r.stderr.startswith("hydrolab: error: File too large while writing")
    assert "raise the file-size limit" in r.stderr and "Traceback" not in r.stderr
    assert digest(out) == before


def test_a_second_run_of_the_same_results_is_refused_naming_the_first(previous, capsys):
    out, before = previous
    with ResultsLock(out, NAME):
        assert cli.main(["run", str(SCENE), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert f"results being written by pid {os.getpid()}" in err and "wait for that run" in err
    assert {k: v for k, v in digest(out).items() if not k.startswith(".")} == before


def test_two_runs_of_one_name_at_once_never_mix_their_files(tmp_path):
    """Two scenes of one name but different materials, started together, several times: each
    run either publishes or is refused naming the other; the files left come from one run."""
    scenes = []
    for k, E in enumerate((2e6, 8e6)):
        data = scene_data(n_steps=400)
        data["material"]["E"] = E
        scenes.append(write_scene(tmp_path, data, f"scene{k}.toml"))
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "hydrolab.cli", "run", "--out", str(out), "--quiet"]
    for _ in range(3):
        runs = [subprocess.Popen(cmd + [str(s)], cwd=ROOT, stderr=subprocess.PIPE, text=True)
                for s in scenes]
        codes = [r.wait() for r in runs]
        errors = [r.stderr.read() for r in runs]
        assert set(codes) <= {0, 2} and 0 in codes, errors
        for code, err in zip(codes, errors):
            assert code == 0 or "results being written by pid" in err, err
        assert sorted(p.name for p in out.iterdir()) == FILES
        import h5py
        with np.load(out / f"{NAME}.npz") as npz, h5py.File(out / f"{NAME}.h5") as h5:
            last = npz["c"].shape[0] - 1
            assert np.array_equal(npz["c"][last], h5[f"c/{last}"][()])
            assert np.array_equal(npz["u"][last], h5[f"u/{last}"][:, 0])


def test_a_killed_runs_temporary_files_are_removed_by_the_next_run(previous):
    out, _ = previous
    stale = out / f".{NAME}.tmp-left-by-sigkill"
    stale.mkdir()
    (stale / f"{NAME}.npz").write_bytes(b"half")
    assert cli.main(["run", str(SCENE), "--out", str(out), "--quiet"]) == 0
    assert sorted(p.name for p in out.iterdir()) == FILES


# --- 2. a scene's name is a name ----------------------------------------------------------

@pytest.mark.parametrize("name", ["../x", "/tmp/x", "a/b", ".hidden", "a b", "..", ""])
def test_a_scene_name_that_is_a_path_is_refused(tmp_path, name):
    data = scene_data()
    data["name"] = name
    with pytest.raises(ValueError, match=r"name = .* allowed a file name matching"):
        Scene(data, "scene")
    path = write_scene(tmp_path, data)
    assert cli.main(["run", str(path), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    assert not (tmp_path / "x.npz").exists() and not (tmp_path / "out").exists()


# --- 3. ordinary failures: one line, checked before computing -------------------------------

@pytest.fixture
def never_run(monkeypatch):
    """Fail the test if a computation starts."""
    from hydrolab.io import runner as run_module
    monkeypatch.setattr(run_module, "integrate", lambda *a, **k: pytest.fail("computed"))


def bad_outputs(tmp_path):
    a_file = tmp_path / "file"
    a_file.write_text("x")
    dangling = tmp_path / "dangling"
    dangling.symlink_to(tmp_path / "missing")
    return {"a file": (a_file, "is not a folder"), "a dangling link": (dangling, "missing folder"),
            "below a file": (a_file / "sub", "is a file")}


@pytest.mark.parametrize("case", ["a file", "a dangling link", "below a file"])
def test_a_bad_output_folder_is_refused_before_computing(tmp_path, capsys, never_run, case):
    out, message = bad_outputs(tmp_path)[case]
    assert cli.main(["run", str(SCENE), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"hydrolab: error: --out {out}") and message in err
    assert err.count("\n") == 1


def test_an_unwritable_output_folder_is_refused_before_computing(tmp_path, capsys, never_run,
                                                                 monkeypatch):
    # as root every folder is writable: the check is exercised through os.access
    monkeypatch.setattr(os, "access", lambda path, mode: Path(path) != tmp_path)
    assert cli.main(["run", str(SCENE), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    assert "is not writable" in capsys.readouterr().err


def test_a_scene_path_that_is_a_folder(tmp_path, capsys):
    assert cli.main(["run", str(tmp_path), "--out", str(tmp_path / "out")]) == 2
    assert "is a folder; allowed a scene file" in capsys.readouterr().err


def test_a_full_disk_is_one_line(tmp_path, capsys, monkeypatch):
    from hydrolab.io import results

    def full(result, path):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(results, "_save_npz", full)
    assert cli.main(["run", str(SCENE), "--out", str(tmp_path), "--quiet"]) == 1
    err = capsys.readouterr().err
    assert err == (f"hydrolab: error: No space left on device while writing "
                   f"{tmp_path / (NAME + '.npz')}; free some space (or raise the file-size "
                   "limit) and run again\n")
    assert list(tmp_path.iterdir()) == []


def test_debug_shows_the_traceback(tmp_path):
    with pytest.raises(ValueError, match="is not a folder"):
        (tmp_path / "f").write_text("x")
        cli.main(["--debug", "run", str(SCENE), "--out", str(tmp_path / "f")])


# --- 4. work that cannot fit is refused before it starts --------------------------------

def test_an_oversize_scene_is_refused_with_its_estimate(tmp_path, capsys):
    with (SCENES / "example3_traction.toml").open("rb") as f:
        data = tomllib.load(f)
    data["geometry"].update(nx=200_000, ny=40_000)                 # 8e9 cells
    with pytest.raises(MemoryError, match=r"needs about .* GiB \(the largest part, .*\) and the limit is"):
        Scene(data, "big")
    path = write_scene(tmp_path, data)
    assert cli.main(["run", str(path), "--out", str(tmp_path), "--quiet"]) == 2
    assert "--memory-limit" in capsys.readouterr().err


def test_the_limit_can_be_set(tmp_path, capsys):
    assert cli.main(["run", str(SCENE), "--out", str(tmp_path), "--quiet",
                     "--memory-limit", "1K"]) == 2
    assert "the limit is 9.54e-07 GiB" in capsys.readouterr().err
    assert cli.main(["run", str(SCENE), "--out", str(tmp_path), "--quiet",
                     "--memory-limit", "2G"]) == 0


def test_the_estimate_brackets_a_measured_run():
    """The estimate is meant to err on the high side by less than an order of magnitude:
    the factor nonzeros it assumes against those a real factorization stores."""
    from hydrolab.io import memory
    from hydrolab.problem import assemble_system
    from hydrolab.solve.stepping import BDF2, Operators
    with (SCENES / "example4_symmetric_load.toml").open("rb") as f:
        data = tomllib.load(f)
    scene = Scene(data, "ex4")
    ops = Operators(assemble_system(scene.problem))
    y0 = np.zeros(ops.n_u + scene.problem.mesh.n_nodes)
    BDF2().step(ops, [(0.0, y0)], 1.0, 1)
    stored = sum(16.0 * f.nnz_factors for f in ops.linear.factors)
    assumed = memory.estimate(data)["factors"]                   # the one factor kept
    assert stored <= assumed <= 10 * stored


# --- 5. contradictory or unphysical input ---------------------------------------------

def layer_with(**kw):
    from hydrolab.problem import layer
    return layer(**kw)


def test_a_negative_total_concentration_prescribed_is_refused():
    with pytest.raises(ValueError, match=r"dirichlet\[1\] \(c on 'right'\) prescribes c = -200 .* c0 \+ c = -41"):
        layer_with(c_b=-200.0)
    with pytest.raises(ValueError, match=r"initial_c = -160 .* allowed >= -c0 = -159"):
        layer_with(initial_c=-160.0)


def test_a_traction_and_a_displacement_on_one_component_are_refused():
    """Refused when every loaded node is held in that component, under any names; a traction
    on an edge with one of its nodes held (a support at a corner) is a load, and allowed."""
    from hydrolab.fem.elements import get
    from hydrolab.mesh import line, rectangle, with_node_set
    from hydrolab.problem import Dirichlet, Problem, Traction, traction
    with pytest.raises(ValueError, match=r"traction\[0\] \(t_x on 'right'\) acts only on nodes whose "
                                         r"x-displacement dirichlet\[1\] \(u on 'right'\)"):
        Problem(line(1e-3, 4), get("line2"), Material(),
                dirichlet=(Dirichlet("u", "left", 0.0), Dirichlet("u", "right", 1e-6)),
                tractions=(Traction("right", -1e3),))
    mesh = with_node_set(rectangle(2e-3, 1e-3, 4, 2), "top_nodes",
                         lambda xy: np.isclose(xy[:, 1], 1e-3))
    held = (Dirichlet("ux", "bottom", 0.0), Dirichlet("uy", "bottom", 0.0))
    with pytest.raises(ValueError, match=r"traction\[0\] \(t_y on 'top'\) acts only on nodes whose "
                                         r"y-displacement .*dirichlet\[2\] \(uy on 'top_nodes'\)"):
        Problem(mesh, get("q4"), Material(), dirichlet=held + (Dirichlet("uy", "top_nodes", 0.0),),
                tractions=(traction("top", 0.0, -1e3),))
    corner = with_node_set(mesh, "corner", lambda xy: np.isclose(xy[:, 0], 0) & np.isclose(xy[:, 1], 1e-3))
    Problem(corner, get("q4"), Material(), dirichlet=held + (Dirichlet("uy", "corner", 0.0),),
            tractions=(traction("top", 0.0, -1e3),))


def test_two_probes_with_one_name_are_refused():
    data = scene_data()
    data["probe"][1]["name"] = data["probe"][0]["name"]
    with pytest.raises(ValueError, match=r"probe\[1\]: name 'top' is given to two probes"):
        Scene(data, "scene")


def test_an_option_the_scheme_ignores_is_refused_naming_both():
    with pytest.raises(ValueError, match=r"time: theta = 0.7 is out of range for scheme 'backward-euler'"):
        Scene(scene_data(theta=0.7), "scene")


def test_the_printed_convention_exactly_at_its_bound_is_refused():
    m0 = Material()
    at_bound = Material(convention="printed", c0=m0.oedometric / m0.RT)
    assert abs(at_bound.storage(at_bound.oedometric)) < 1e-15
    with pytest.raises(ValueError, match="ill-posed"):
        layer_with(material=at_bound, c_b=1.0)


@pytest.mark.filterwarnings("ignore::hydrolab.solve.bounds.MonotonicityWarning")
def test_a_run_that_drives_the_total_concentration_below_zero_says_where_and_when():
    """A consistent capacity with steps far below the monotonicity bound undershoots ahead
    of a sudden load by about 2 % of it: with c_b = 10⁴ mol/m³ the interior dips by some
    200 mol/m³, below −c0 = −159, and the run says where, when and how far."""
    data = scene_data(scheme="backward-euler", n_steps=5, grid="uniform", t_end=0.5,
                      capacity="consistent")
    del data["time"]["first_step"], data["time"]["hold_steps"]
    data["dirichlet"][1]["value"] = 1e4
    data["geometry"]["n_el"] = 40
    with pytest.warns(NegativeConcentrationWarning, match=r"falls below zero.*first at t = .* s at node \d+ \(x = .* m\), -?\d"):
        run(Scene(data, "undershoot"))


# --- 6. messages that name the right thing ---------------------------------------------

def test_messages_name_the_parameter_that_is_wrong(tmp_path):
    from hydrolab.problem import Field, table
    with pytest.raises(ValueError, match=r"^values = \[0.0, nan\] out of range: allowed finite"):
        table([0.0, 1.0], [0.0, np.nan])
    data = scene_data()
    data["dirichlet"][1]["value"] = float("inf")
    with pytest.raises(ValueError, match=r"dirichlet\[1\].value.value: inf is out of range: allowed a finite number$"):
        Scene(data, "scene")
    bad = tmp_path / "bad.toml"
    bad.write_text("name = 'x'\n[geometry\n")
    with pytest.raises(ValueError, match=rf"^{bad}: not valid TOML: .*line 2"):
        Scene.from_toml(bad)
    with pytest.raises(ValueError, match=r"^body_force = <function .* allowed None or a Field"):
        from hydrolab.fem.elements import get
        from hydrolab.mesh import line
        from hydrolab.problem import Dirichlet, Problem
        Problem(line(1e-3, 2), get("line2"), Material(), dirichlet=(Dirichlet("u", "left", 0.0),),
                body_force=lambda x, t: 0 * x)
    with pytest.raises(ValueError, match=r"^Field: fn = 3.0 is out of range"):
        Field(3.0)


def test_a_plain_function_of_time_is_a_time_function():
    p = layer_with(c_b=lambda t: 10.0 * min(t / 100.0, 1.0))
    from hydrolab.solve import integrate
    *_, (t, s) = integrate(p, [0.0, 50.0, 200.0])
    assert s.c[-1] == 10.0


def gmsh_square(path: Path, flip: bool = False) -> Path:
    import meshio
    points = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [2, 0], [2, 1]], dtype=float)
    quads = np.array([[0, 1, 2, 3], [1, 4, 5, 2]])
    if flip:
        quads[1] = [1, 4, 4, 2]                       # a repeated node: a degenerate cell
    meshio.write(path, meshio.Mesh(points, [("quad", quads)]), file_format="gmsh22", binary=False)
    return path


def test_broken_and_missing_mesh_files_are_named(tmp_path):
    from hydrolab.mesh import from_meshio
    with pytest.raises(FileNotFoundError, match=rf"{tmp_path / 'none.msh'}: no such mesh file"):
        from_meshio(tmp_path / "none.msh")
    good = gmsh_square(tmp_path / "good.msh")
    assert from_meshio(good).n_el == 2
    truncated = tmp_path / "truncated.msh"
    truncated.write_text(good.read_text()[: len(good.read_text()) // 2])
    with pytest.raises(ValueError, match=rf"^{truncated}: cannot be read as a mesh"):
        from_meshio(truncated)
    with pytest.raises(ValueError, match=rf"^{tmp_path / 'bad.msh'}: cell 1 repeats a node"):
        from_meshio(gmsh_square(tmp_path / "bad.msh", flip=True))


def test_inverted_and_degenerate_cells_are_refused_when_the_problem_is_built():
    from dataclasses import replace
    from hydrolab.fem.elements import get
    from hydrolab.mesh import rectangle
    from hydrolab.problem import Problem, rollers
    mesh = rectangle(2.0, 1.0, 2, 1)
    inverted = replace(mesh, cells=mesh.cells[:, [0, 3, 2, 1]])
    with pytest.raises(ValueError, match=r"^mesh: cell 0 is inverted \(Jacobian determinant"):
        Problem(inverted, get("q4"), Material(), dirichlet=rollers("left", "bottom"))
    flat = replace(mesh, nodes=mesh.nodes * [1.0, 0.0])
    with pytest.raises(ValueError, match=r"^mesh: cell 0 is degenerate"):
        Problem(flat, get("q4"), Material(), dirichlet=rollers("left", "bottom"))


# --- 7. files honour the umask ---------------------------------------------------------

def test_results_files_honour_the_umask(tmp_path):
    old = os.umask(0o022)
    try:
        assert cli.main(["run", str(SCENE), "--out", str(tmp_path), "--quiet"]) == 0
        write_atomic(tmp_path / "single.txt", lambda p: p.write_text("x"))
    finally:
        os.umask(old)
    modes = {p.name: p.stat().st_mode & 0o777 for p in tmp_path.iterdir()}
    assert modes == {**{f: 0o644 for f in FILES}, "single.txt": 0o644}


# --- 8. binary results -----------------------------------------------------------------

def test_the_xdmf_holds_no_heavy_data(previous):
    """The XML describes; the arrays are in HDF5: the .xdmf grows with the number of time
    levels by a few hundred bytes each, not with the mesh."""
    out, _ = previous
    r = np.load(out / f"{NAME}.npz")
    per_level = (out / f"{NAME}.xdmf").stat().st_size / r["times"].size
    assert per_level < 1000
    assert (out / f"{NAME}.h5").stat().st_size > r["c"].nbytes + r["u"].nbytes
