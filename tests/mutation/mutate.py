"""Mutation testing: break hydrolab's physics on purpose, one change at a time, and check that
the fast suite notices.

``python tests/mutation/mutate.py`` (``make mutate``) reads ``mutations.toml`` beside this file.
Each mutation is a small textual change of one source file (``find`` must occur exactly
once; ``tests/test_mutations.py`` keeps the list applicable to the current code).  Each
worker gets a private copy of the whole project (everything but ``.git``, the venv and
outputs), and the fast suite (unit tests and doctests, without the notebooks) must first pass
on an unmutated copy: a test that fails there would "catch" every mutation that reaches it.
Then, for each mutation, a copy is mutated and the fast suite runs on it with ``-x``: the
first failing test is the one that caught it.  The files named in ``hint`` run first, so that
a mutation is usually caught in seconds; if they pass, the whole fast suite runs.  Results
go to ``RESULTS.md``.
"""
from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
#: what a copy of the project leaves out (history, environments, outputs, caches)
LEAVE_OUT = (".git", ".venv", "out", "__pycache__", "*.egg-info", ".ipynb_checkpoints",
             ".pytest_cache", "RESULTS.md")
#: the fast suite: everything ``make test`` runs except the notebooks, the browser tests, the
#: benchmark smoke run and the exercises run by nbgrader (none a physics check of its own)
FAST = ("hydrolab", "tests")
#: (and the check that every mutation applies: on a mutated copy it fails by construction)
SKIP = ("tests/test_browser.py", "tests/test_book.py", "tests/test_bench.py", "tests/test_exercises.py",
        "tests/test_mutations.py", "tests/mutation")


@dataclass(frozen=True)
class Mutation:
    """One deliberate bug: replace ``find`` by ``replace`` in ``file``."""

    id: str
    file: str
    find: str
    replace: str
    what: str
    hint: tuple = ()


def load(path: Path = HERE / "mutations.toml") -> list[Mutation]:
    """The mutations of the list, each checked to apply to the current source exactly once."""
    with path.open("rb") as f:
        rows = tomllib.load(f)["mutation"]
    out = [Mutation(r["id"], r["file"], r["find"], r["replace"], r["what"], tuple(r.get("hint", ())))
           for r in rows]
    ids = [m.id for m in out]
    if len(set(ids)) != len(ids):
        raise SystemExit(f"mutations.toml: duplicate ids {sorted({i for i in ids if ids.count(i) > 1})}")
    for m in out:
        n = (ROOT / m.file).read_text().count(m.find)
        if n != 1:
            raise SystemExit(f"mutation {m.id}: `find` occurs {n} times in {m.file}; allowed exactly 1")
    return out


def _pytest(workdir: Path, targets, timeout: float, stop_first: bool = True,
            workers: int = 1) -> tuple[int, str]:
    spread = ["-n", str(workers), "--dist", "loadgroup"] if workers > 1 else []
    cmd = [sys.executable, "-m", "pytest", *(["-x"] if stop_first else []), *spread, "-q",
           "-p", "no:cacheprovider",
           "-o", "addopts=--doctest-modules", "-W", "ignore::DeprecationWarning",
           *(f"--ignore={s}" for s in SKIP), *targets]
    # one BLAS thread per run: the runs share the cores
    env = {**os.environ, "MPLBACKEND": "Agg", "PYTHONDONTWRITEBYTECODE": "1",
           "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
    try:
        done = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True, timeout=timeout, env=env)
    except subprocess.TimeoutExpired:
        return -1, "timeout"
    return done.returncode, done.stdout + done.stderr


def _first_failure(output: str) -> str:
    hit = re.search(r"^(?:FAILED|ERROR) (\S+)", output, re.M)
    return hit.group(1) if hit else "?"


def check(m: Mutation, workdir: Path, timeout: float) -> dict:
    """Apply ``m`` in ``workdir`` (a copy of the project), run the hint files then the fast
    suite, restore the file; returns {"id", "caught_by", "seconds"} ("" if not caught)."""
    target = workdir / m.file
    pristine = target.read_text()
    start = time.perf_counter()
    try:
        target.write_text(pristine.replace(m.find, m.replace, 1))
        for targets in ([h for h in m.hint], list(FAST)):
            if not targets:
                continue
            code, out = _pytest(workdir, targets, timeout)
            if code == -1:
                return {"id": m.id, "caught_by": "timeout", "seconds": time.perf_counter() - start}
            if code != 0:
                return {"id": m.id, "caught_by": _first_failure(out), "seconds": time.perf_counter() - start}
        return {"id": m.id, "caught_by": "", "seconds": time.perf_counter() - start}
    finally:
        target.write_text(pristine)


def _workspace(base: Path, k: int) -> Path:
    """A copy of the whole project (``LEAVE_OUT`` left out), symlinks copied as links."""
    work = base / f"copy{k}"
    shutil.copytree(ROOT, work, symlinks=True, ignore=shutil.ignore_patterns(*LEAVE_OUT))
    return work


def baseline(work: Path, timeout: float, workers: int) -> None:
    """Run the fast suite on the unmutated copy ``work`` (on ``workers`` pytest-xdist
    workers); SystemExit naming the failures unless it passes (a failure there would pass for
    a caught mutation)."""
    code, out = _pytest(work, list(FAST), timeout, stop_first=False, workers=workers)
    if code != 0:
        failed = re.findall(r"^(?:FAILED|ERROR) (\S+)", out, re.M) or [out[-2000:]]
        raise SystemExit("the fast suite fails on an unmutated copy of the project, so a "
                         "mutation could look caught when nothing caught it; fix these first:\n  "
                         + "\n  ".join(failed))


def report(mutations, results, seconds: float) -> str:
    by_id = {r["id"]: r for r in results}
    caught = sum(1 for r in results if r["caught_by"] and r["caught_by"] != "timeout")
    lines = ["# Mutation testing: results", "",
             f"{caught} of {len(mutations)} mutations caught by the fast suite "
             f"(unit tests and doctests, no notebooks); {seconds:.0f} s wall time on "
             f"{os.cpu_count()} cores.", "",
             "| id | mutation | caught by | s |", "|---|---|---|---|"]
    for m in mutations:
        r = by_id[m.id]
        lines.append(f"| {m.id} | {m.what} | {('`' + r['caught_by'] + '`') if r['caught_by'] else '**not caught**'} "
                     f"| {r['seconds']:.0f} |")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("ids", nargs="*", help="run only these mutations (default: all)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="mutations at once")
    parser.add_argument("--timeout", type=float, default=900.0, help="seconds per pytest run")
    parser.add_argument("--out", default=str(HERE / "RESULTS.md"), help="results file")
    args = parser.parse_args(argv)
    mutations = load()
    if args.ids:
        unknown = set(args.ids) - {m.id for m in mutations}
        if unknown:
            parser.error(f"unknown mutation ids {sorted(unknown)}")
        mutations = [m for m in mutations if m.id in args.ids]
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="hydrolab-mutate-") as base:
        spaces = [_workspace(Path(base), k) for k in range(max(1, args.jobs))]
        print("the fast suite on an unmutated copy first ...", flush=True)
        baseline(spaces[0], args.timeout, len(spaces))
        free = list(spaces)

        def one(m):
            work = free.pop()
            try:
                r = check(m, work, args.timeout)
            finally:
                free.append(work)
            print(f"{m.id:28s} {r['caught_by'] or 'NOT CAUGHT':60s} {r['seconds']:6.1f} s", flush=True)
            return r
        with ThreadPoolExecutor(max_workers=len(spaces)) as pool:
            results = list(pool.map(one, mutations))
    text = report(mutations, results, time.perf_counter() - start)
    if not args.ids:
        Path(args.out).write_text(text)
    print(text)
    return 0 if all(r["caught_by"] and r["caught_by"] != "timeout" for r in results) else 1


if __name__ == "__main__":
    raise SystemExit(main())
