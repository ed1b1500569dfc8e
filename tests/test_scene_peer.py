"""The peers of the gallery's Mandel and Cryer scenes (``benchmarks/scene_peer.py``:
scikit-fem and NGSolve, for both) solve hydrolab's discrete problem: on the same mesh
and time grid, their centre concentration and Mandel's plate settlement equal hydrolab's to
round-off, and a peer broken on purpose (a sign, the hoop strain, the BDF2 coefficients) is
seen.  The cost benchmark's quick mode writes its files with agreement at round-off (its
timings are printed figures only: no timing is asserted).

The bound, 1e-10 relative to the history's largest value: both codes solve the same linear
systems, differing only in the summation order of assembly and in the factorization; the
Jacobi-scaled step matrices have condition numbers of ~1e2 on these grids, so each solve
agrees to ~1e2 · 2.2e-16, and the 21 solves of a run (BDF2 is stable: nothing grows) to
~5e-13.  Measured: below 1e-14.  Any change of the model moves the histories by far more
(the mutations below: > 0.1).
"""
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))

import scene_peer                                                   # noqa: E402
from hydrolab.verify.gallery.measure import histories, scene        # noqa: E402

BOUND = 1e-10
GRIDS = {"mandel": ({"nx": 8, "ny": 2}, {"n_steps": 20}), "cryer": ({"n": 4}, {"n_steps": 20})}


def gap(peer: dict, ours: dict, key: str) -> float:
    return float(np.abs(peer[key] - ours[key]).max() / np.abs(ours[key]).max())


@pytest.fixture(scope="module")
def runs():
    """{case: (peer inputs, hydrolab's histories)} on the small grids."""
    out = {}
    for case, (geometry, time) in GRIDS.items():
        sc = scene(case, geometry, time)
        out[case] = scene_peer.scene_inputs(sc), histories(sc)
    return out


def run(inputs: dict, solver: str) -> dict:
    """The scikit-fem peer with ``solver``, or ("ngsolve") the NGSolve one."""
    if solver == "ngsolve":
        pytest.importorskip("ngsolve")
        return scene_peer.run_ngsolve(inputs)
    return scene_peer.run_peer(inputs, solver)


PEERS = [(case, solver) for case in GRIDS for solver in scene_peer.SOLVERS]
PEERS += [(case, "ngsolve") for case in GRIDS]


@pytest.mark.parametrize(("case", "solver"), PEERS)
def test_the_peer_equals_hydrolab_to_round_off(runs, case, solver):
    inputs, ours = runs[case]
    peer = run(inputs, solver)
    assert peer["t"].tolist() == ours["t"].tolist()
    assert peer["n_factorizations"] == ours["t"].size          # the undrained start and every step
    keys = ["c:centre"] + (["plate"] if case == "mandel" else [])
    assert all(gap(peer, ours, k) <= BOUND for k in keys), {k: gap(peer, ours, k) for k in keys}
    assert ours["c:centre"].max() > ours["c:centre"][0]             # the Mandel-Cryer rise is there


def _flip_sign(material):
    return -material.chi * material.RT


MUTATIONS = {"coupling sign": ("chemical", _flip_sign, ("mandel", "cryer")),
             "no hoop strain": ("hoop", lambda u, w: 0.0 * u[0], ("cryer",)),
             "constant-step BDF2": ("coefficients", lambda w: (1.5, 2.0, 0.5), ("mandel", "cryer"))}


BROKEN = [(case, solver, mutation) for case, solver in PEERS if solver != "same"
          for mutation, (_, _, cases) in MUTATIONS.items() if case in cases]


@pytest.mark.parametrize(("case", "solver", "mutation"), BROKEN)
def test_a_broken_peer_is_seen(runs, monkeypatch, case, solver, mutation):
    name, broken, _ = MUTATIONS[mutation]
    monkeypatch.setattr(scene_peer, name, broken)
    inputs, ours = runs[case]
    assert gap(run(inputs, solver), ours, "c:centre") > 1e4 * BOUND


def test_a_scene_the_peer_does_not_write_is_refused():
    sc = scene("mandel", {"nx": 2, "ny": 1}, {"n_steps": 2, "scheme": "backward-euler"})
    with pytest.raises(ValueError, match="scheme"):
        scene_peer.scene_inputs(sc)


def test_the_quick_cost_run_writes_its_files(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    subprocess.run([sys.executable, str(ROOT / "benchmarks" / "scene_cost.py"), "--quick",
                    "--out", str(tmp_path)], check=True, capture_output=True, env=env, timeout=300)
    data = json.loads((tmp_path / "scene_cost_quick.json").read_text())
    text = (tmp_path / "scene_cost_quick.md").read_text()
    assert text.count("| Mandel 8 × 2") == 2                  # a row of times, one of agreement
    assert len(data["runs"]) == 2 and data["threads"] == 1
    for figures in data["runs"].values():
        assert {"hydrolab", "peer superlu", "peer same"} <= set(figures["median_s"])
        assert all(v <= BOUND for code in figures["agreement"].values() for v in code.values())


@pytest.mark.parametrize("solver", ["superlu", "ngsolve"])
def test_the_peers_match_on_non_affine_cells(solver):
    """The shipped distorted Mandel scene (interior nodes moved, 16 × 8, 60 steps): the
    quadrature of both codes meets non-polynomial integrands there, and still agrees."""
    from hydrolab.io import Scene
    from hydrolab.io.scene import SCENES
    sc = Scene.from_toml(SCENES / "gallery_mandel_distorted.toml")
    ours, peer = histories(sc), run(scene_peer.scene_inputs(sc), solver)
    assert max(gap(peer, ours, k) for k in ("c:centre", "plate")) <= BOUND
