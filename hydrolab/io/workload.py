"""How much work a run or a sweep is, estimated from its numbers before anything is built:
runs × steps × unknowns, the time that takes and the memory it needs, printed before the work
starts, and a refusal above :data:`LIMIT_SECONDS` unless the user forces it (``--force``).

The time of one run is ``steps × (PER_STEP + PER_UNKNOWN_STEP × unknowns)`` seconds of one
core, times :data:`NEWTON` for the nonlinear rungs (Newton iterations and the tangent per
step).  The three constants are **fitted** on this project's machines (``benchmarks/work_estimate.py``
prints the measured time over the estimate for shipped scenes: 0.75 to 1.3 there, in
``benchmarks/results/work_estimate.md``; an order of magnitude for other machines and solvers,
the basis of a refusal, not a prediction).  A sweep's time is the mean estimate of up
to :data:`SAMPLE` of its points, evenly spread, times the number of points
(:mod:`hydrolab.sweep.preflight`).
"""
from __future__ import annotations

from . import memory
from ..errors import InputError

#: seconds of one core per time step (the step's fixed cost: Python, the right-hand side)
PER_STEP = 8e-4
#: seconds of one core per unknown and time step (the solve with the stored factor)
PER_UNKNOWN_STEP = 4e-6
#: the nonlinear rungs' cost over the linear model's (Newton iterations per step)
NEWTON = 18.0
#: an estimate above this is refused unless forced: one hour of one core
LIMIT_SECONDS = 3600.0


def count(data: dict) -> tuple[int, int]:
    """(time steps, unknowns) of a scene's tables; (0, 0) when its numbers are unusable
    (validation, which follows, names them)."""
    try:
        n_nodes, _, _, dim = memory.sizes(data.get("geometry", {}))
        steps = max(int(data.get("time", {}).get("n_steps", 1)), 1)
    except (TypeError, ValueError):
        return 0, 0
    return steps, (dim + 1) * n_nodes


def seconds(data: dict) -> float:
    """Estimated seconds of one core for the scene's tables ``data`` (module docstring)."""
    steps, unknowns = count(data)
    factor = 1.0 if data.get("model", "linear") == "linear" else NEWTON
    return factor * steps * (PER_STEP + PER_UNKNOWN_STEP * unknowns)


def duration(s: float) -> str:
    """``s`` seconds as a person reads it: 40 s, 12 min, 3.5 h, 2.1 days."""
    if s < 90:
        return f"{s:.2g} s"
    if s < 5400:
        return f"{s / 60:.2g} min"
    return f"{s / 3600:.2g} h" if s < 172800 else f"{s / 86400:.2g} days"


def check(what: str, s: float, limit: float | None = LIMIT_SECONDS) -> None:
    """Refuse (InputError naming the estimate, the limit and ``--force``) an estimate of
    ``s`` seconds above ``limit`` (None: no limit, the work was forced)."""
    if limit is not None and s > limit:
        raise InputError(f"{what}: estimated {duration(s)} of one core, above the limit of "
                         f"{duration(limit)}; coarsen it (fewer steps, cells or points), "
                         "or pass --force to run it anyway")


def run_summary(data: dict, name: str) -> str:
    """The line printed before a run: its size, estimated time and memory."""
    steps, unknowns = count(data)
    need = memory.total(memory.estimate(data))
    return (f"{name}: {steps} steps × {unknowns} unknowns, estimated {duration(seconds(data))} "
            f"of one core and {need / memory.GIB:.2g} GiB")
