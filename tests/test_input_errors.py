"""Bad input and bugs are told apart: every refusal of the package is a
:class:`hydrolab.errors.InputError` (a ``ValueError``), and only that type is reported as bad
input by the command line (exit 2, one line) or recorded as a failed point by a sweep.  A
``ValueError`` from inside NumPy (a shape bug) propagates with its traceback."""
import ast
from pathlib import Path

import numpy as np
import pytest

from hydrolab import cli
from hydrolab.course.examples import SCENES
from hydrolab.errors import InputError
from hydrolab.sweep import task

ROOT = Path(__file__).resolve().parent.parent
SCENE = SCENES / "example2_reduced_1d.toml"


def _shape_bug(*args, **kwargs):
    return np.ones(3) + np.ones(4)               # ValueError: operands could not be broadcast


def test_the_package_raises_no_bare_value_error():
    """A refusal written as ``raise ValueError`` would be taken for a bug by the CLI."""
    bare = []
    for path in sorted((ROOT / "hydrolab").rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Raise) and node.exc is not None:
                call = node.exc.func if isinstance(node.exc, ast.Call) else node.exc
                if isinstance(call, ast.Name) and call.id == "ValueError":
                    bare.append(f"{path.relative_to(ROOT)}:{node.lineno}")
    assert bare == []


def test_a_refusal_is_an_input_error_and_still_a_value_error():
    from hydrolab.mesh import line
    with pytest.raises(InputError, match="n_el = 0 is out of range"):
        line(1.0, 0)
    assert issubclass(InputError, ValueError)


def test_cli_reports_input_errors_in_one_line(tmp_path, capsys, monkeypatch):
    import hydrolab.io as io

    def refuse(*args, **kwargs):
        raise InputError("probe = 'x' is out of range: allowed one of ['base']")
    monkeypatch.setattr(io, "run", refuse)
    assert cli.main(["run", str(SCENE), "--out", str(tmp_path), "--quiet"]) == 2
    assert "error: probe = 'x' is out of range" in capsys.readouterr().err


def test_cli_lets_a_shape_bug_through_with_its_traceback(tmp_path, monkeypatch):
    import hydrolab.io as io
    monkeypatch.setattr(io, "run", _shape_bug)
    with pytest.raises(ValueError, match="could not be broadcast"):
        cli.main(["run", str(SCENE), "--out", str(tmp_path), "--quiet"])
    assert not any(tmp_path.glob("*.npz"))


def test_a_sweep_records_a_refused_point_but_raises_a_bug(monkeypatch):
    scene = {"name": "x"}

    def refuse(*args, **kwargs):
        raise InputError("ill-posed: c0 out of range")
    monkeypatch.setattr(task, "scene_of", refuse)
    out = task.run_point(scene, "s.toml", (), ())
    assert out["status"] == "failed" and "InputError: ill-posed" in out["message"]
    monkeypatch.setattr(task, "scene_of", _shape_bug)
    with pytest.raises(ValueError, match="could not be broadcast"):
        task.run_point(scene, "s.toml", (), ())
