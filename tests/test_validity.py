"""The validity map of the linear model against rung 1, its reading for a scene, and what
``hydrolab run`` reports."""
import numpy as np
import pytest

from hydrolab import cli
from hydrolab.course.examples import SCENES, load
from hydrolab.io import Scene, run
from hydrolab.io.linearisation import advice, before
from hydrolab.post import fit_rate
from hydrolab.post.validity import estimate
from hydrolab.post.validity_table import MAP
from hydrolab.verify import validity


@pytest.mark.parametrize("family,index", [("swelling", 5), ("consolidation", 3), ("plate", 4)])
def test_the_shipped_map_is_what_the_code_computes(family, index):
    """The table is a cache: one point per family recomputed agrees to the Newton tolerance."""
    point = MAP[family][index]
    again = validity.sweep(family, [point["load"]])[0]
    for key, value in point.items():
        assert again[key] == pytest.approx(value, rel=1e-8, abs=1e-12), key


@pytest.mark.parametrize("family", sorted(MAP))
def test_the_relative_difference_grows_linearly_with_small_loads(family):
    """The excess content c ε_v is quadratic in the load, so the difference relative to the
    linear fields grows as the load to the first power (first three points)."""
    pts = MAP[family][:3]
    slope = fit_rate([p["load"] for p in pts], [max(p["c"], p["u"]) for p in pts])
    assert abs(slope - 1.0) <= 0.05, slope


def test_crossing_interpolates_log_log_and_says_none_when_never_reached():
    loads = [0.01, 0.1, 1.0]
    assert validity.crossing(loads, [1e-3, 1e-2, 1e-1], 0.05) == pytest.approx(0.5, rel=1e-12)
    assert validity.crossing(loads, [1e-3, 1e-2, 1e-1], 0.2) is None


def test_estimate_reads_the_map_at_its_points_and_keeps_1d_scenes_off_the_plate():
    p = MAP["plate"][6]
    error, family = estimate(p["c_ratio"], 0.0, dim=2)
    assert family == "plate" and error == pytest.approx(max(p["c"], p["u"]), rel=1e-12)
    error_1d, family_1d = estimate(p["c_ratio"], 0.0, dim=1)
    assert family_1d == "swelling" and error_1d < error
    with pytest.raises(ValueError, match="family = 'cube' is out of range"):
        validity.scene("cube", 0.1)


def test_the_papers_example4_is_outside_and_example3_inside_the_linear_range():
    """Example 4 holds 0.6 kmol/m³ against c0 = 0.159 at its ends; Example 3 is a small
    traction with no concentration load."""
    e4, e3 = before(load("example4_symmetric_load").problem), before(load("example3_traction").problem)
    assert e4.c_ratio == pytest.approx(0.6 / 0.159 - 1.0, rel=1e-3) and e4.error > 0.2
    assert e3.c_ratio == 0.0 and e3.error < 0.01
    assert advice(load("example3_traction").problem, e3) is None


def _variant(tmp_path, model):
    """The reduced Example 2 scene with a top-level ``model`` key (before its first table)."""
    path = tmp_path / f"reduced_{model}.toml"
    path.write_text(f'model = "{model}"\n' + (SCENES / "example2_reduced_1d.toml").read_text())
    return path


def test_hydrolab_run_reports_before_and_after_and_warns_on_the_linear_model(tmp_path, capsys):
    assert cli.main(["run", str(SCENES / "example2_reduced_1d.toml"), "--out", str(tmp_path),
                     "--quiet"]) == 0
    out, err = capsys.readouterr()
    assert "model = 'linear'" in out and err == ""
    assert "linearisation before the run" in out and "linearisation after the run" in out
    assert out.count("warning: the linear model's estimated difference from rung 1") == 2
    assert "model = 'log-small-strain' (rung 1" in out


def test_a_scene_chooses_rung1_and_is_not_warned(tmp_path, capsys):
    path = _variant(tmp_path, "log-small-strain")
    assert cli.main(["run", str(path), "--out", str(tmp_path / "out"), "--quiet"]) == 0
    out, err = capsys.readouterr()
    assert "model = 'log-small-strain'" in out and "warning" not in out + err
    linear, rung1 = run(load("example2_reduced_1d")), run(Scene.from_toml(path))
    assert np.abs(linear.c - rung1.c).max() > 1.0                  # mol/m³: the model ran


def test_a_bad_model_is_refused_by_key(tmp_path, capsys):
    path = _variant(tmp_path, "quadratic")
    assert cli.main(["run", str(path), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    assert "model: 'quadratic' is out of range: allowed one of" in capsys.readouterr().err
