"""The benchmark's quick mode runs and writes its results (figures, not timed assertions)."""
import json
import os
import subprocess
import sys
from pathlib import Path

BENCH = Path(__file__).resolve().parent.parent / "benchmarks" / "bench.py"


def test_quick_benchmark_writes_json_and_markdown(tmp_path):
    """The quick run writes both files; its figures obey the fairness rules they claim (the
    bandwidth probe out of cache, one thread count, the peers' errors equal to hydrolab's
    on the same discretisation, every level's cheapest setting reaching it)."""
    out = subprocess.run([sys.executable, str(BENCH), "--quick", "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bench_quick.json", "bench_quick.md"]
    r = json.loads((tmp_path / "bench_quick.json").read_text())
    m = r["machine"]
    assert m["probe_MiB"] >= 8 * m["cache_MiB"] and m["read_GBps"] > 0
    assert m["threads"] == os.cpu_count()
    assert set(r["work_precision"]) == {"layer_1d", "rollers_plate_2d", "manufactured_2d"}
    for case in r["work_precision"].values():
        assert case["rows"] and all(row["time"] > 0 and row["error"] > 0 for row in case["rows"])
        levels = [c["level"] for c in case["cheapest"]]
        assert levels == sorted(levels, reverse=True)          # one cheapest setting per level
        assert all(c["error"] <= c["level"] for c in case["cheapest"] + case.get("cheapest_peer", []))
    for name in ("layer_1d", "rollers_plate_2d"):
        case = r["work_precision"][name]
        assert case["peer_rows"] and case["same"] and len(case["best_vs_best"]) == 3
        for pair in case["same"]:
            # the same discrete solution: the errors differ only by the error integrals'
            # quadratures (Gauss of degree 2p + 2 here, 2p in scikit-fem) and round-off
            assert abs(pair["ours_error"] / pair["peer_error"] - 1) < 1e-3, pair
        for duel in case["best_vs_best"]:
            if "missing" not in duel:
                assert duel["ours_error"] <= duel["level"] and duel["peer_error"] <= duel["level"]
                assert duel["ratio"] == duel["peer_time"] / duel["ours_time"]
    rows = r["scaling"]["rows"]
    assert set(rows) == {"hydrolab", "peer_same", "peer_superlu", "hydrolab_bdf2"}
    for code_rows in rows.values():
        assert [x["unknowns"] for x in code_rows] == sorted(x["unknowns"] for x in code_rows)
        assert all("failed" not in x and x["peak_rss_MiB"] > 0 for x in code_rows)
        # end to end holds every phase
        assert all(x["end_to_end"] >= x["assembly"] + x["factorization"] + x["steps_100"]
                   for x in code_rows)
    same = {x["unknowns"]: x["solver"] for x in rows["peer_same"]}
    assert all(same[x["unknowns"]] == x["solver"] for x in rows["hydrolab"])   # same solver
    text = (tmp_path / "bench_quick.md").read_text()
    assert "## Scaling" in text and "Best against best" in text and "Same discretisation" in text


GALLERY = BENCH.with_name("gallery_cost.py")


def test_quick_gallery_benchmark_writes_its_tables(tmp_path):
    """Two rungs per ladder: each error falls as the ladder climbs (a ladder that does not
    converge would make every 'time to an error' meaningless)."""
    out = subprocess.run([sys.executable, str(GALLERY), "--quick", "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]
    text = (tmp_path / "gallery_quick.md").read_text()
    assert "## mandel" in text and "## cryer" in text
    rows = [line.split("|") for line in text.splitlines() if line.startswith("| Q")]
    errors = [float(r[5]) for r in rows if len(r) == 7]
    assert len(errors) == 12 and all(a > b for a, b in zip(errors[0::2], errors[1::2]))


SWEEP = BENCH.with_name("sweep_scaling.py")


def test_quick_sweep_scaling_writes_its_measures_and_model(tmp_path):
    """The sweep engine's overhead, efficiency and the model of scaling are printed as
    figures (no timed assertion: the machine is shared); the model's efficiencies lie in
    (0, 1]."""
    import pytest
    pytest.importorskip("distributed")
    out = subprocess.run([sys.executable, str(SWEEP), "--quick", "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    text = (tmp_path / "sweep_quick.md").read_text()
    assert "per-task overhead" in text and "not a measurement" in text
    model_rows = [line for line in text.splitlines() if "runs" in line and line.count("|") == 6]
    effs = [float(v) for row in model_rows for v in row.split("|")[3:6]]
    assert len(effs) == 21 and all(0 < e <= 1 for e in effs)
