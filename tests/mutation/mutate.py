"""Mutation testing: break hydrolab's physics on purpose, one change at a time, and check that
the fast suite notices.

``python tests/mutation/mutate.py`` (``make mutate``) reads ``mutations.toml`` beside this file.
Each mutation is a small textual change of one source file (``find`` must occur exactly
once).  For each, a private copy of the project is mutated and the fast suite (unit tests
and doctests, without the notebooks) runs on it with ``-x``: the first failing test is
the one that caught it.  The files named in ``hint`` run first, so that a mutation is usually
caught in seconds; if they pass, the whole fast suite runs.  Results go to ``RESULTS.md``.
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
COPY = ("hydrolab", "tests", "scenes", "pyproject.toml")
#: the fast suite: everything ``make test`` runs except the notebooks, the browser tests, the
#: benchmark smoke run and the exercises run by nbgrader (none a physics check of its own)
FAST = ("hydrolab", "tests")
SKIP = ("tests/test_browser.py", "tests/test_book.py", "tests/test_bench.py", "tests/test_exercises.py",
        "tests/mutation")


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


def _pytest(workdir: Path, targets, timeout: float) -> tuple[int, str]:
    cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider",
           "-o", "addopts=--doctest-modules", "-W", "ignore::DeprecationWarning",
           *(f"--ignore={s}" for s in SKIP), *targets]
    env = {**os.environ, "MPLBACKEND": "Agg", "PYTHONDONTWRITEBYTECODE": "1"}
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
    work = base / f"copy{k}"
    for name in COPY:
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, work / name, ignore=shutil.ignore_patterns("__pycache__", "mutation"))
        else:
            work.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, work / name)
    return work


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
