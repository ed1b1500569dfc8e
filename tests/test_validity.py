"""The validity map of the linear model against rung 1, its reading for a scene, and what
``hydrolab run`` reports."""
import dataclasses

import numpy as np
import pytest

import pages

from hydrolab import cli
from hydrolab.course.examples import SCENES, load
from hydrolab.io import Scene, run
from hydrolab.io.linearisation import advice, before
from hydrolab.problem import layer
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
    for keys in (("c", "u"), ("c2", "u2"), ("c12", "u12")):
        if keys[0] in pts[0]:                            # every family has rung 2
            slope = fit_rate([p["load"] for p in pts], [max(p[keys[0]], p[keys[1]]) for p in pts])
            assert abs(slope - 1.0) <= 0.05, (keys, slope)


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
    assert out.count("warning: the linear model's estimated difference from rung 2") == 2
    assert "model = 'finite-strain' (rung 2" in out


def test_a_1d_scene_on_rung1_is_sent_to_rung2_and_on_rung2_is_not_warned(tmp_path, capsys):
    """Example 2's 1D reduction (c/c0 = 0.63, ε ≈ 0.22): rung 1 is estimated 8 % from rung 2."""
    assert cli.main(["run", str(_variant(tmp_path, "log-small-strain")), "--out", str(tmp_path / "a"),
                     "--quiet"]) == 0
    out, _ = capsys.readouterr()
    assert "warning: rung 1's estimated difference from rung 2" in out and "model = 'finite-strain'" in out
    path = _variant(tmp_path, "finite-strain")
    assert cli.main(["run", str(path), "--out", str(tmp_path / "b"), "--quiet"]) == 0
    out, err = capsys.readouterr()
    assert "model = 'finite-strain'" in out and "warning" not in out + err
    linear, rung2 = run(load("example2_reduced_1d")), run(Scene.from_toml(path))
    assert np.abs(linear.c - rung2.c).max() > 1.0                  # mol/m³: the model ran


def test_a_bad_model_is_refused_by_key(tmp_path, capsys):
    path = _variant(tmp_path, "quadratic")
    assert cli.main(["run", str(path), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    assert "model: 'quadratic' is out of range: allowed one of" in capsys.readouterr().err


def test_the_model_that_serves_is_the_lowest_rung_within_five_percent_of_the_richest():
    """A 1D layer: below the 5 % crossing of linear against rung 2 the linear model serves;
    between it and rung 1's own 5 % crossing against rung 2, rung 1; above, rung 2.  A plate in
    plane strain reads rung 2 from the plate family (Example 1, c/c0 = 0.63, is past rung 1's
    5 % crossing there, 0.088); in plane stress, where rung 2 is refused, rung 1 is the
    richest."""
    from hydrolab.io.linearisation import measured, serving
    p1 = layer(c_b=1.0, n_el=4)
    pts = MAP["swelling"]
    lin2 = validity.crossing([q["load"] for q in pts], [max(q["c2"], q["u2"]) for q in pts], 0.05)
    r12 = validity.crossing([q["load"] for q in pts], [max(q["c12"], q["u12"]) for q in pts], 0.05)
    assert lin2 < r12
    m = lambda r: measured(p1, r, 0.0, "before")
    assert serving(p1, m(0.5 * lin2)) is None
    assert serving(p1, m(0.5 * (lin2 + r12))) == "log-small-strain"
    assert serving(p1, m(2 * r12)) == "finite-strain"
    p2 = load("example1_free_swelling").problem
    m2 = before(p2)
    plate = MAP["plate"]
    r12_plate = validity.crossing([q["load"] for q in plate if "c12" in q],
                                  [max(q["c12"], q["u12"]) for q in plate if "c12" in q], 0.05)
    assert m2.c_ratio > r12_plate and serving(p2, m2) == "finite-strain"
    stress = dataclasses.replace(p2, plane="stress")
    m_stress = before(stress)
    assert m_stress.error2 is None and serving(stress, m_stress) == "log-small-strain"


def test_the_models_page_states_the_maps_crossings():
    """The models page's table of crossing loads is the map's, to the digits it prints; a crossing
    beyond the map is written "not by <largest load> (<difference there>)"."""
    import re
    from pathlib import Path
    names = {"swelling layer": "swelling", "free plate": "plate", "consolidation": "consolidation"}
    pairs = {"linear vs rung 1": ("c", "u"), "linear vs rung 2": ("c2", "u2"), "rung 1 vs rung 2": ("c12", "u12")}
    text = pages.text("models")
    rows = re.findall(r"^\| (swelling layer|free plate|consolidation) \| ([^|]+?) \| [^|]+ \| ([^|]+) \| ([^|]+) \| ([^|]+) \|$",
                      text, flags=re.M)
    assert len(rows) == 9
    for family, pair, *cells in rows:
        pts = [p for p in MAP[names[family]] if pairs[pair][0] in p]
        loads, diffs = [p["load"] for p in pts], [max(p[k] for k in pairs[pair]) for p in pts]
        for level, cell in zip(validity.LEVELS, cells):
            value = validity.crossing(loads, diffs, level)
            if value is None:
                assert cell.startswith(f"not by {loads[-1]:.2g}"), (family, pair, cell)
                percent = re.search(r"\((\d+) %\)", cell)
                assert percent is None or round(100 * diffs[-1]) == int(percent.group(1))
            else:
                digits = len(cell.split(".")[1])
                assert round(value, digits) == float(cell), (family, pair, level, value, cell)
