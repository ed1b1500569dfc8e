"""``hydrolab run SCENE.toml [--out DIR]`` and ``hydrolab reproduce [--out DIR]``."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path


def _run(args) -> int:
    from .run import run, write_npz, write_xdmf
    from .scene import Scene
    scene = Scene.from_toml(args.scene)
    result = run(scene, progress=not args.quiet)
    out = Path(args.out)
    for path in (write_npz(result, out / f"{scene.name}.npz"),
                 write_xdmf(result, out / f"{scene.name}.xdmf")):
        print(f"wrote {path}")
    print(f"{scene.name}: {result.times.size} time levels to t = {result.times[-1]:.4g} s "
          f"in {result.wall_time:.2f} s")
    return 0


def _reproduce(args) -> int:
    from .reproduce import format_summary, reproduce
    _, rows = reproduce(args.out, progress=not args.quiet)
    print(format_summary(rows))
    print(f"figures and results in {args.out}/")
    return 0


def main(argv=None) -> int:
    import matplotlib
    matplotlib.use("Agg")            # the command line writes files; notebooks keep theirs
    parser = argparse.ArgumentParser(prog="hydrolab", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    p_run = sub.add_parser("run", help="run one scene file")
    p_run.add_argument("scene", help="a scene TOML file (see scenes/)")
    p_run.add_argument("--out", default="out", help="output folder (default out/)")
    p_run.add_argument("--quiet", action="store_true", help="no progress bar")
    p_run.set_defaults(func=_run)
    p_rep = sub.add_parser("reproduce", help="run the paper's four examples, write figures")
    p_rep.add_argument("--out", default="out/examples", help="output folder")
    p_rep.add_argument("--quiet", action="store_true", help="no progress bar")
    p_rep.set_defaults(func=_reproduce)
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (ValueError, FileNotFoundError) as err:
        print(f"hydrolab: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
