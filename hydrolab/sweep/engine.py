"""Running a sweep: its points in tasks of ``batch`` runs on ``dask.distributed`` (a
``LocalCluster`` of processes by default, or the scheduler at an address), or in this process
(``workers=0``); each finished task is written to the store as it arrives, so an interrupted
sweep resumes where it stopped.  Dask does the scheduling, the retries after a lost worker
and the dashboard; this module only hands it the runs."""
from __future__ import annotations

import contextlib
import logging
import os
import signal
import time
from pathlib import Path

from .store import Store
from .task import run_batch, scene_of
from ..errors import InputError
from ..io.signals import checkpoint, signals_held

#: seconds between looks at the finished tasks and the signals caught
POLL = 0.05


def _times(sweep):
    """The output times of the first point's scene (histories need one grid for all)."""
    if any(o.kind == "history" for o in sweep.outputs):
        swept = [p.path for p in sweep.parameters if p.path.startswith("time.")]
        if swept:
            raise InputError(f"output history with the time grid swept ({swept}): allowed "
                             "final, peak or error outputs when time entries vary")
    return scene_of(sweep.scene, sweep.source, sweep.points()[0][1]).times()


def _batches(sweep, pending: list, batch: int) -> list:
    points = dict(sweep.points())
    todo = [(ix, points[ix]) for ix in pending]
    return [todo[k:k + batch] for k in range(0, len(todo), batch)]


@contextlib.contextmanager
def _client(scheduler: str | None, workers: int | None, say):
    """A dask client: to ``scheduler`` if given, else to a new LocalCluster of ``workers``
    single-threaded processes (default: the machine's cores)."""
    from dask.distributed import Client, LocalCluster
    if scheduler:
        client = Client(scheduler)
        cluster = None
    else:
        cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                               processes=True, dashboard_address=":0",
                               # Dask's own logs stay off stderr: the cancelled tasks'
                               # warnings, and a worker's heartbeat that fails while the
                               # cluster shuts down after Ctrl-C (an ERROR, seen under load);
                               # a task's error reaches the client through its future
                               silence_logs=logging.CRITICAL)
        client = Client(cluster)
    say(f"dask dashboard: {client.dashboard_link}")
    client.run(warm_worker)                          # every worker imports the package once, now
    try:
        yield client
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def warm_worker() -> None:
    """Import what a run needs (the first task would otherwise pay it), and leave SIGINT to
    the client: Ctrl-C in a terminal reaches every process of its group, and a worker that
    died of it would be restarted, its task rerun, with warnings on stderr."""
    from . import task  # noqa: F401
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _bar(total: int, progress: bool, name: str):
    from tqdm.auto import tqdm
    return tqdm(total=total, unit="run", desc=name, disable=not progress)


def run(sweep, scheduler: str | None = None, workers: int | None = None,
        batch: int | None = None, progress: bool = True, say=print):
    """Run every pending point of ``sweep`` and return its dataset (xarray).  ``workers=0``
    runs in this process; otherwise Dask (see the module docstring)."""
    from .. import __version__
    store = Store(sweep, _times(sweep), __version__)
    pending = store.pending()
    session = store.start_session()
    tasks = _batches(sweep, pending, batch or sweep.batch)
    args = (sweep.scene, sweep.source)
    with _bar(len(pending), progress, Path(sweep.store).stem) as bar:
        if workers == 0 and not scheduler:
            for chunk in tasks:
                checkpoint()
                _record(store, run_batch(*args, chunk, sweep.outputs), session, bar)
        elif tasks:
            _on_dask(scheduler, workers, say, store, session, bar,
                     [(*args, chunk, sweep.outputs) for chunk in tasks])
    return store.dataset()


def _on_dask(scheduler, workers, say, store, session: int, bar, tasks: list) -> None:
    """Run ``tasks`` (run_batch's arguments) on Dask, storing each as it returns.

    SIGINT and SIGTERM are held while Dask runs (an interrupt raised inside its event loop or
    its close can be lost, or turn into a CancelledError traceback): the loop stops at the
    next poll, the tasks left are cancelled, the cluster closes, and the signal is delivered
    then, every finished point stored."""
    from dask.distributed import as_completed
    with signals_held() as caught, _client(scheduler, workers, say) as client:
        futures = as_completed([client.submit(run_batch, *task, pure=False) for task in tasks])
        while not futures.is_empty() and not caught:
            if not futures.has_ready():
                time.sleep(POLL)
                continue
            for future in futures.next_batch(block=False):
                _record(store, future.result(), session, bar)
        if caught:
            client.cancel(list(futures.futures))


def _record(store, results: list, session: int, bar) -> None:
    for index, result in results:
        store.write(index, result, session)
        bar.update(1)


__all__ = ["run", "warm_worker"]
