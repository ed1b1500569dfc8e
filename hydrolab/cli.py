"""``hydrolab run SCENE.toml [--out DIR]``, ``hydrolab reproduce [--out DIR]``,
``hydrolab verify [--out DIR]`` and ``hydrolab sweep SWEEP.toml [--workers N] [--scheduler
ADDR]`` (the sweep extra).

Every expected failure is one line on stderr naming the file or key and what to do, with exit
status 2 for bad usage or input, 1 for a failure while running or writing (a full disk), 130
after an interrupt (SIGINT) and 143 after SIGTERM; ``--debug`` shows the traceback instead.
The output folder is checked before any computing, and results are published as one unit
(see :mod:`hydrolab.io.outputs`): after any of these the previous results are whole.
"""
from __future__ import annotations

import argparse
import sys

from .io.memory import GIB
from .errors import InputError
from .io.signals import Terminated, raised_as_exceptions

INPUT_ERRORS = (InputError, FileNotFoundError, IsADirectoryError, NotADirectoryError,
                PermissionError, MemoryError)


def memory_size(text: str) -> float:
    """Bytes from "8G", "500M", "2.5e9" (binary units)."""
    units = {"K": 2.0**10, "M": 2.0**20, "G": GIB, "T": 2.0**40}
    try:
        value = float(text[:-1]) * units[text[-1].upper()] if text[-1:].upper() in units else float(text)
    except ValueError:
        value = -1.0
    if not value > 0:
        raise argparse.ArgumentTypeError(f"--memory-limit {text!r}: allowed a size > 0 such as 8G")
    return value


def workers_count(text: str) -> int:
    """The --workers value: an integer >= 0 (0 runs the points in this process)."""
    try:
        value = int(text)
    except ValueError:
        value = -1
    if value < 0:
        raise argparse.ArgumentTypeError(f"--workers {text!r}: allowed an integer >= 0 "
                                         "(0 runs the points in this process)")
    return value


def _run(args) -> int:
    from .io import Scene, linearisation, run, workload, write_results
    from .io.outputs import ResultsLock, check_output_dir, check_targets
    from .io.results import result_names
    out = check_output_dir(args.out)
    scene = Scene.from_toml(args.scene, memory_limit=args.memory_limit,
                            time_limit=None if args.force else workload.LIMIT_SECONDS)
    print(workload.run_summary(scene.data, scene.name))
    first = linearisation.before(scene.problem)
    print(f"{scene.name}: model = {scene.problem.model!r}; {first}")
    _advise(scene, first)
    with ResultsLock(out, scene.name):
        check_targets(out, result_names(scene.name))     # before the run, not after it
        result = run(scene, progress=not args.quiet)
        for path in write_results(result, out):
            print(f"wrote {path}")
    last = result.linearisation[-1]
    print(f"{scene.name}: {last}")
    _advise(scene, last)
    print(f"{scene.name}: {result.times.size} time levels to t = {result.times[-1]:.4g} s "
          f"in {result.wall_time:.2f} s")
    return 0


def _advise(scene, measures) -> None:
    from .io.linearisation import advice
    text = advice(scene.problem, measures)
    if text:
        print(f"{scene.name}: warning: {text}")          # stdout: stderr is for errors


def _reproduce(args) -> int:
    from .course.examples import format_summary, reproduce
    from .io.outputs import check_output_dir
    check_output_dir(args.out)
    _, rows = reproduce(args.out, progress=not args.quiet)
    print(format_summary(rows))
    print(f"figures and results in {args.out}/")
    return 0


def _verify(args) -> int:
    from .course.figures import write_verification_figures
    from .io.outputs import check_output_dir
    from .verify.studies import format_table, table
    check_output_dir(args.out)
    rows = table()
    print(format_table(rows))
    for path in write_verification_figures(args.out):
        print(f"wrote {path}")
    bad = [r for r in rows if abs(r[4] - r[5]) > 0.15]
    print(f"{len(rows) - len(bad)} of {len(rows)} rates within 0.15 of theory")
    return 1 if bad else 0


def _sweep(args) -> int:
    """Run (or resume) a sweep file; needs the sweep extra (Dask, xarray, Zarr)."""
    try:
        from .sweep import from_toml, run
    except ImportError as err:
        raise InputError(f"hydrolab sweep needs the sweep extra: pip install 'hydrolab[sweep]' "
                         f"({err})") from None
    from .io import workload
    from .sweep import preflight
    sweep = from_toml(args.sweep)
    line, seconds, need = preflight.sweep_summary(sweep)
    print(line)                                     # before the store or any point is made
    workload.check(sweep.source, seconds, None if args.force else workload.LIMIT_SECONDS)
    preflight.check_store_memory(sweep, need)
    ds = run(sweep, scheduler=args.scheduler, workers=args.workers, batch=args.batch,
             progress=not args.quiet)
    status = ds["status"].values
    print(f"{sweep.store}: {int((status == 1).sum())} ok, {int((status == 2).sum())} failed, "
          f"{int((status == 0).sum())} pending, of {status.size}")
    return 0


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="hydrolab", description=__doc__.splitlines()[0])
    p.add_argument("--debug", action="store_true", help="show tracebacks")
    sub = p.add_subparsers(dest="command", required=True)
    p_run = sub.add_parser("run", help="run one scene file")
    p_run.add_argument("scene", help="a scene TOML file (see scenes/)")
    p_run.add_argument("--out", default="out", help="output folder (default out/)")
    p_run.add_argument("--quiet", action="store_true", help="no progress bar")
    p_run.add_argument("--memory-limit", type=memory_size, default=None,
                       help="refuse scenes estimated to need more (default: the memory available)")
    p_run.add_argument("--force", action="store_true", help="run even when the estimated "
                       "time is above the limit (one hour of one core)")
    p_run.set_defaults(func=_run)
    p_rep = sub.add_parser("reproduce", help="run the paper's four examples, write figures")
    p_rep.add_argument("--out", default="out/examples", help="output folder")
    p_rep.add_argument("--quiet", action="store_true", help="no progress bar")
    p_rep.set_defaults(func=_reproduce)
    p_ver = sub.add_parser("verify", help="the 1D verification table and its figures")
    p_ver.add_argument("--out", default="out", help="folder for the figures (created)")
    p_ver.set_defaults(func=_verify)
    p_sw = sub.add_parser("sweep", help="run or resume a parameter sweep on Dask")
    p_sw.add_argument("sweep", help="a sweep TOML file")
    p_sw.add_argument("--scheduler", default=None, help="a Dask scheduler's address "
                      "(default: a local cluster)")
    p_sw.add_argument("--workers", type=workers_count, default=None,
                      help="local workers (default: the cores; 0 runs in this process)")
    p_sw.add_argument("--batch", type=int, default=None, help="runs per task (default: the file's)")
    p_sw.add_argument("--quiet", action="store_true", help="no progress bar")
    p_sw.add_argument("--force", action="store_true", help="run even when the estimated "
                      "time is above the limit (one hour of one core)")
    p_sw.set_defaults(func=_sweep)
    return p


def main(argv=None) -> int:
    import matplotlib
    matplotlib.use("Agg")            # the command line writes files; notebooks keep theirs
    args = parser().parse_args(argv)
    try:
        with raised_as_exceptions():
            return args.func(args)
    except (KeyboardInterrupt, Terminated, OSError, MemoryError, InputError) as err:
        if args.debug:
            raise
        status, message = _explain(err)
        print(f"hydrolab: {message}", file=sys.stderr)
        return status


def _explain(err: BaseException) -> tuple[int, str]:
    """The exit status and the one line for an expected failure (see the module docstring)."""
    if isinstance(err, KeyboardInterrupt):
        return 130, "interrupted; earlier results are unchanged"
    if isinstance(err, Terminated):
        return 143, "terminated; earlier results are unchanged"
    if isinstance(err, MemoryError) and not str(err):
        return 1, ("error: out of memory while running (the estimate before the run fell "
                   "short); use a coarser mesh, fewer time levels or points")
    if isinstance(err, INPUT_ERRORS):
        return 2, f"error: {err}"
    from .io.outputs import disk_full
    hint = "; free some space (or raise the file-size limit) and run again" if disk_full(err) else ""
    return 1, f"error: {err.strerror or err}{hint}"


if __name__ == "__main__":
    raise SystemExit(main())
