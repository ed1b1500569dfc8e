"""Run a script against another checkout of hydrolab (a git worktree of an older commit, say),
for before/after timings run alternately.

With the editable install of ``make``, ``import hydrolab`` goes through an import finder that
comes before ``sys.path``: pointing PYTHONPATH at another checkout still imports this one.
This runner drops that finder, puts the other checkout first, and prints which ``hydrolab``
was imported before running the script.

    git worktree add /tmp/before <commit>
    .venv/bin/python benchmarks/other_checkout.py /tmp/before my_timing.py [args...]
"""
from __future__ import annotations

import runpy
import sys
from pathlib import Path


def use(checkout: Path) -> None:
    """Make ``import hydrolab`` load the package of ``checkout`` (a folder holding hydrolab/)."""
    if not (checkout / "hydrolab" / "__init__.py").is_file():
        raise SystemExit(f"checkout = {str(checkout)!r}: allowed a folder that holds "
                         "hydrolab/__init__.py")
    def editable(finder) -> bool:
        name = getattr(finder, "__module__", "") + getattr(finder, "__name__", "")
        return "editable" in name.lower()
    sys.meta_path[:] = [f for f in sys.meta_path if not editable(f)]
    sys.path.insert(0, str(checkout))


def main(argv: list[str]) -> None:
    if len(argv) < 2:
        raise SystemExit(__doc__)
    checkout, script = Path(argv[0]).resolve(), argv[1]
    use(checkout)
    import hydrolab
    print(f"hydrolab from {Path(hydrolab.__file__).parent}", file=sys.stderr)
    sys.argv = [script, *argv[2:]]
    runpy.run_path(script, run_name="__main__")


if __name__ == "__main__":
    main(sys.argv[1:])
