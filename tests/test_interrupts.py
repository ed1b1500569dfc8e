"""Interrupts where they used to be lost: a signal that lands while the .h5 is written, during
a finaliser (the exception it raised there was swallowed, "Exception ignored", and the new set
was published with exit 0), and the random-moment harness itself
(``hydrolab.verify.interrupts``, whose 20-per-phase counts are in INTERRUPTS.md)."""
import signal

import pytest
from test_faults import FILES, NAME, SCENE, child, digest

from hydrolab.verify import interrupts


@pytest.fixture
def previous(tmp_path):
    from hydrolab import cli
    out = tmp_path / "out"
    assert cli.main(["run", str(SCENE), "--out", str(out), "--quiet"]) == 0
    return out, digest(out)


@pytest.mark.parametrize("sig, status", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
@pytest.mark.parametrize("at", [1, 20])
def test_a_signal_during_a_finaliser_while_writing_the_h5_is_not_lost(previous, sig, status, at):
    """The signal lands while an object is being finalised during the .h5 writing (HDF5's
    objects are dropped at every level): Python raises the handler's exception inside the
    finaliser, where it is printed as "Exception ignored" and lost, and the run went on to
    publish the new set with exit 0.  It must end with the conventional status, one line,
    the previous set whole."""
    out, before = previous
    r = child(f"""
        import os
        import numpy
        from hydrolab.io import xdmf
        class Dropped:
            def __del__(self):
                os.kill(os.getpid(), {int(sig)})
                for _ in range(1000):           # the handler runs here, inside __del__
                    pass
        class Numpy:
            count = 0
            def __getattr__(self, name):
                return getattr(numpy, name)
            def asarray(self, *args, **kw):
                Numpy.count += 1
                if Numpy.count == {at}:
                    Dropped()
                return numpy.asarray(*args, **kw)
        xdmf.np = Numpy()
        from hydrolab import cli
        raise SystemExit(cli.main(["run", "{SCENE}", "--out", "{out}", "--quiet"]))
    """)
    assert r.returncode == status, r.stderr
    assert r.stderr.strip().count("\n") == 0 and "earlier results are unchanged" in r.stderr
    assert "Exception ignored" not in r.stderr and "Traceback" not in r.stderr
    assert digest(out) == before and sorted(before) == FILES


def test_a_signal_swallowed_during_the_steps_stops_the_run_there(previous, tmp_path):
    """A SIGINT whose exception a finaliser swallows at step 5 (as a Newton run once went on
    for a minute after Ctrl-C): the run stops at that step, not at its end, exit 130, and
    Python's "Exception ignored" report of it is left out (the signal is raised again)."""
    out, before = previous
    counted = tmp_path / "steps.txt"
    r = child(f"""
        import atexit, os
        from hydrolab.io import runner
        class Dropped:
            def __del__(self):
                os.kill(os.getpid(), 2)
                for _ in range(1000):
                    pass
        real, seen = runner.integrate, [0]
        def counting(*args, **kw):
            for item in real(*args, **kw):
                seen[0] += 1
                if seen[0] == 5:
                    Dropped()
                yield item
        runner.integrate = counting
        atexit.register(lambda: open("{counted}", "w").write(str(seen[0])))
        from hydrolab import cli
        raise SystemExit(cli.main(["run", "{SCENE}", "--out", "{out}", "--quiet"]))
    """)
    assert r.returncode == 130, r.stderr
    assert "Exception ignored" not in r.stderr and r.stderr.strip().count("\n") == 0
    assert int(counted.read_text()) == 5             # stopped there; 41 levels run to the end
    assert digest(out) == before


def test_one_random_moment_of_writing_ends_right():
    """One trial of the harness, the .h5 being written (20 per phase: INTERRUPTS.md)."""
    t = interrupts.measure(["h5"], trials=1, seed=1, say=lambda *_: None)["h5"]
    assert t.right + t.finished_first == 1 and not t.wrong, t.wrong


def _stored(store) -> int:
    import xarray as xr
    try:
        return int((xr.open_zarr(store, consolidated=True)["status"].values == 1).sum())
    except (OSError, KeyError, ValueError):
        return 0


def test_ctrl_c_during_a_sweep_on_two_workers_keeps_its_points(tmp_path):
    """SIGINT to the process group (Ctrl-C) once a point is stored: exit 130 and one line
    (before: a CancelledError or KeyboardInterrupt traceback from Dask, its warnings about
    the cancelled tasks, once the signal lost), every stored point whole.  Ten times the
    harness's steps a point: with its own, a loaded machine stored all twelve points between
    the first and the signal."""
    pytest.importorskip("distributed")
    import os
    import time
    argv = interrupts.sweep_folder(tmp_path, steps=(2000, 4000, 6000))
    child, read = interrupts.start(argv, tmp_path)
    try:
        assert interrupts.marks(read, child, "enter sweep")[-1][0] == "enter sweep"
        end = time.monotonic() + 120
        while _stored(tmp_path / "runs.zarr") < 1 and time.monotonic() < end:
            time.sleep(0.05)
        os.killpg(child.pid, signal.SIGINT)
        _, err = child.communicate(timeout=60)
    finally:
        os.close(read)
    assert child.returncode == 130, err
    assert err.strip() == "hydrolab: interrupted; earlier results are unchanged"
    assert interrupts.sweep_whole(tmp_path).endswith("points stored")
    assert 1 <= _stored(tmp_path / "runs.zarr") < 12


def test_the_harness_reports_a_mixed_set(previous, tmp_path):
    """The judge of a run's files can fail: the .npz of another run beside the previous
    .xdmf and .h5 is a mixed set."""
    from hydrolab import cli
    out, _ = previous
    before = interrupts.snapshot(tmp_path)
    assert interrupts.run_set_whole(tmp_path, before) == "previous"
    other = tmp_path / "other.toml"
    other.write_text(SCENE.read_text().replace("n_steps = 40", "n_steps = 30"))
    assert cli.main(["run", str(other), "--out", str(tmp_path / "o2"), "--quiet"]) == 0
    (out / f"{NAME}.npz").write_bytes((tmp_path / "o2" / f"{NAME}.npz").read_bytes())
    assert interrupts.run_set_whole(tmp_path, before).startswith("mixed")
