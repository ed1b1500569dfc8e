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
    on the same discretisation, every level's cheapest setting reaching it, NGSolve's ratios
    and targets taken from its rows)."""
    out = subprocess.run([sys.executable, str(BENCH), "--quick", "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "bench_quick.json", "bench_quick.md", "ladder_quick.md", "scene_cost_quick.json",
        "scene_cost_quick.md"]
    r = json.loads((tmp_path / "bench_quick.json").read_text())
    m = r["machine"]
    assert m["probe_MiB"] >= 8 * m["cache_MiB"] and m["read_GBps"] > 0
    assert m["threads"] == os.cpu_count()
    assert set(r["work_precision"]) == {"layer_1d", "rollers_plate_2d", "manufactured_2d"}
    for case in r["work_precision"].values():
        assert case["rows"] and all(row["time"] > 0 and row["error"] > 0 for row in case["rows"])
        levels = [c["level"] for c in case["cheapest"]]
        assert levels == sorted(levels, reverse=True)          # one cheapest setting per level
        parts = [case] + list(case.get("other_peers", {}).values())
        assert all(c["error"] <= c["level"] for p in parts for c in case["cheapest"]
                   + p.get("cheapest_peer", []))
    for name in ("layer_1d", "rollers_plate_2d"):
        # the same discrete solution: the errors differ only by the error integrals'
        # quadratures (Gauss of degree 2p + 2 here, 2p in scikit-fem) and round-off
        _check_peer(r["work_precision"][name],
                    lambda pair: abs(pair["ours_error"] / pair["peer_error"] - 1) < 1e-3)
    # NGSolve's c is integrated by hydrolab's quadrature: the errors differ by round-off alone,
    # at most Λ (2 k κ ε) c_b |Ω|^½ / ‖c‖ ≈ 2e-11 (the bound of tests/test_ngsolve_peer.py
    # for these meshes, κ ≤ 310, and k = 30 steps; a relative gap would be this over the error)
    _check_peer(r["work_precision"]["rollers_plate_2d"]["other_peers"]["ngsolve"],
                lambda pair: abs(pair["ours_error"] - pair["peer_error"]) < 1e-10)
    _check_scaling(r["scaling"])
    # one row per target, each with its figures; the scenes' peers agree with hydrolab
    works = [t["work"] for t in r["targets"]]
    assert len(works) == 16 and len(set(works)) == 16
    assert all(isinstance(t["met"], bool) and t["measured"] for t in r["targets"])
    for run in r["scenes"]["runs"].values():
        assert all(max(g.values()) <= 1e-10 for g in run["agreement"].values()), run["agreement"]
    assert r["voila"] == {"skipped": "not measured in a quick run"}
    # the wall time's split (the profile of the make-bench target): every part, within it
    parts = r["section_s"]
    assert set(parts) == {"machine", "1D work–precision", "2D work–precision", "manufactured 2D",
                          "scaling", "scenes", "ladder", "Voilà"}
    assert all(t >= 0 for t in parts.values()) and sum(parts.values()) <= r["wall_time_s"]
    # the scenes' NGSolve peer runs both scenes, Cryer's included, at round-off agreement
    assert all("peer ngsolve" in run["median_s"] for run in r["scenes"]["runs"].values())
    # the ladder's cost: every rung on the 1D layer and on Example 3's plate, rung 2 in 2D
    # with its Newton iterations (each step iterates at least once) and a time per step
    ladder = {(x["scene"], x["variant"]): x for x in r["ladder"]["rows"]}
    rung2 = ladder["example3_traction", "rung 2, full Newton"]
    assert not rung2["failed"] and rung2["iters_mean"] >= 1 and rung2["per_step"] > 0
    assert ladder["example3_traction", "linear"]["ratio"] == 1.0
    text = (tmp_path / "bench_quick.md").read_text()
    assert "## Targets" in text and "| 1D layer, error ≤ 1e-03 |" in text
    assert ", of which machine " in text and " scaling " in text
    assert "## Scaling" in text and "Best against best" in text and "Same discretisation" in text
    assert "### Second peer: ngsolve" in text and "NGSolve / hydrolab, end to end" in text
    assert "## The model ladder's cost" in text and "| example3_traction | rung 2, full Newton |" in text


def _check_peer(part, agree):
    """A peer's rows, duels and matched pairs (whose errors ``agree(pair)``)."""
    assert part["peer_rows"] and part["same"] and len(part["best_vs_best"]) == 3
    for pair in part["same"]:
        assert agree(pair), pair
    for duel in part["best_vs_best"]:
        if "missing" not in duel:
            assert duel["ours_error"] <= duel["level"] and duel["peer_error"] <= duel["level"]
            assert duel["ratio"] == duel["peer_time"] / duel["ours_time"]
            assert duel["rounds"] == 5                   # a quick run: its five rounds only


def _check_scaling(scaling):
    rows = scaling["rows"]
    assert set(rows) == {"hydrolab", "peer_same", "peer_superlu", "hydrolab_bdf2",
                         "ngsolve_serial", "ngsolve_threads"}
    for code_rows in rows.values():
        assert [x["unknowns"] for x in code_rows] == sorted(x["unknowns"] for x in code_rows)
        assert all("failed" not in x and x["peak_rss_MiB"] > 0 for x in code_rows)
        # end to end holds every phase
        assert all(x["end_to_end"] >= x["assembly"] + x["factorization"] + x["steps_100"]
                   for x in code_rows)
    same = {x["unknowns"]: x["solver"] for x in rows["peer_same"]}
    assert all(same[x["unknowns"]] == x["solver"] for x in rows["hydrolab"])   # same solver
    sizes = [x["unknowns"] for x in rows["hydrolab"]]
    for code in ("ngsolve_serial", "ngsolve_threads"):       # every size, PARDISO, Q1 like ours
        assert [x["unknowns"] for x in rows[code]] == sizes
        assert all(x["solver"] == "pardiso" and x["nnz_factors"] > 0 for x in rows[code])
    for ratio in scaling["ratios"]:
        n = ratio["unknowns"]
        times = {c: next(x["end_to_end"] for x in rows[c] if x["unknowns"] == n) for c in rows
                 if c in ("hydrolab", "ngsolve_serial", "ngsolve_threads")}
        best = min(times["ngsolve_serial"], times["ngsolve_threads"])
        assert ratio["ngsolve_best_end_to_end"] == best / times["hydrolab"]
    targets = [t for t in scaling["targets"] if t["what"].startswith("NGSolve")]
    assert len(targets) == 3                                 # 1e4 end to end; BE, BDF2 memory
    assert all(t["met"] == (t["value"] >= 1.3 if "end to end" in t["what"] else t["value"] <= 1)
               for t in targets)


def test_a_duel_runs_its_rounds_then_until_each_side_has_run_long_enough(monkeypatch):
    """At least ``rounds`` alternating rounds; more while either side has run less than
    ``seconds`` in all (the slower side reaches it first, the faster decides), never more
    than ``most``; the medians are of every round.  The clock is a counter here: each call
    of a side advances it by that side's cost."""
    sys.path.insert(0, str(BENCH.parent))
    import work_precision as wp
    clock = [0.0]
    monkeypatch.setattr(wp.time, "perf_counter", lambda: clock[0])
    calls = {"fast": 0, "slow": 0}

    def side(name, cost):
        def run():
            calls[name] += 1
            clock[0] += cost * calls[name]           # the k-th call costs k · cost
        return run
    out = wp.interleaved({"fast": side("fast", 0.01), "slow": side("slow", 0.1)}, rounds=5,
                         seconds=1.0, most=51)
    # the fast side has run 0.01 · k(k+1)/2 s after k rounds: 1 s first at k = 14
    assert out["rounds"] == 14 and calls == {"fast": 14, "slow": 14}
    # medians of the costs 1..14 (the clock's differences carry its sums' round-off)
    assert abs(out["fast"] - 0.075) < 1e-12 and abs(out["slow"] - 0.75) < 1e-12
    calls.update(fast=0, slow=0)
    assert wp.interleaved({"fast": side("fast", 0.01), "slow": side("slow", 0.1)},
                          rounds=5, seconds=0.0)["rounds"] == 5
    calls.update(fast=0, slow=0)
    assert wp.interleaved({"fast": side("fast", 1e-6), "slow": side("slow", 1e-6)},
                          rounds=5, seconds=1.0, most=9)["rounds"] == 9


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
