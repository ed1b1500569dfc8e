"""``hydrolab run SCENE.toml [--out DIR]``, ``hydrolab reproduce [--out DIR]`` and
``hydrolab verify [--out DIR]``."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path


def _run(args) -> int:
    from .io import Scene, run, write_npz, write_xdmf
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
    from .course.examples import format_summary, reproduce
    _, rows = reproduce(args.out, progress=not args.quiet)
    print(format_summary(rows))
    print(f"figures and results in {args.out}/")
    return 0


def _verify(args) -> int:
    from .course.figures import write_verification_figures
    from .verify.studies import format_table, table
    rows = table()
    print(format_table(rows))
    for path in write_verification_figures(args.out):
        print(f"wrote {path}")
    bad = [r for r in rows if abs(r[4] - r[5]) > 0.15]
    print(f"{len(rows) - len(bad)} of {len(rows)} rates within 0.15 of theory")
    return 1 if bad else 0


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
    p_ver = sub.add_parser("verify", help="the 1D verification table and its figures")
    p_ver.add_argument("--out", default="out", help="folder for the figures (created)")
    p_ver.set_defaults(func=_verify)
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (ValueError, FileNotFoundError) as err:
        print(f"hydrolab: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
