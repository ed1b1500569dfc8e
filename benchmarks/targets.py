"""The project's speed targets, each with what one ``make bench`` run measured: one row per
target for ``bench.json`` (``"targets"``), ``bench.md`` and the README's table (a test holds
the README to ``bench.json``).

Ratios are peer time / hydrolab time (above 1: hydrolab is faster), except the memory rows
(hydrolab / NGSolve: at most 1 wanted), the step's (one step / its bound) and the times.
"""
from __future__ import annotations

LEVELS = ("1e-03", "3e-04", "1e-04")


def _duels(case: dict) -> dict:
    """{level text: duel} of a work-precision case's best-against-best rows."""
    return {f"{d['level']:.0e}": d for d in case.get("best_vs_best", [])}


def _ratio(duel) -> float | None:
    return None if duel is None or "missing" in duel else duel["ratio"]


def _row(work, target, measured, met, detail="") -> dict:
    return {"work": work, "target": target, "measured": measured, "met": bool(met),
            "detail": detail}


def work_precision(r: dict) -> list[dict]:
    """The 1D layer against the baseline (≥ 2) and the 2D plate against scikit-fem and
    NGSolve (≥ 1.5 each), best against best at each level."""
    wp = r["work_precision"]
    out = []
    one = _duels(wp["layer_1d"])
    for level in LEVELS:
        v = _ratio(one.get(level))
        out.append(_row(f"1D layer, error ≤ {level}", "≥ 2× the vectorised baseline",
                        [v], v is not None and v >= 2.0))
    plate = wp["rollers_plate_2d"]
    skfem, ngs = _duels(plate), _duels(plate.get("other_peers", {}).get("ngsolve", {}))
    for level in LEVELS:
        v = [_ratio(skfem.get(level)), _ratio(ngs.get(level))]
        out.append(_row(f"2D plate, error ≤ {level}, best against best",
                        "≥ 1.5× scikit-fem and ≥ 1.5× NGSolve", v,
                        all(x is not None and x >= 1.5 for x in v)))
    return out


def scaling(r: dict) -> list[dict]:
    """End to end against NGSolve at 10⁴, 10⁵, 10⁶; the step's bound; memory."""
    got = {t["key"]: t for t in r["scaling"]["targets"] if "key" in t}
    out = []
    for size, least in (("10000", 1.3), ("100000", 1.3), ("1000000", 1.2)):
        t = got.get(f"ngsolve_end_to_end_{size}")
        out.append(_row(f"end to end, 101 BE steps, {t['unknowns'] if t else size} unknowns",
                        f"≥ {least}× NGSolve at its best threading",
                        [t and t["value"]], t is not None and t["met"]))
    t = got.get("step_over_bound")
    at = f"{t['unknowns']} unknowns" if t else "the largest size"
    out.append(_row(f"one step at {at} / the stored factor read twice", "≤ 1.5",
                    [t and t["value"]], t is not None and t["met"]))
    for scheme in ("BE", "BDF2"):
        t = got.get(f"ngsolve_memory_{scheme}")
        at = f"{t['unknowns']} unknowns" if t else "the largest size"
        out.append(_row(f"peak memory at {at}, {scheme}, hydrolab / NGSolve", "≤ 1",
                        [t and t["value"]], t is not None and t["met"]))
    return out


def scenes(r: dict) -> list[dict]:
    """Mandel and Cryer on their own grids against scikit-fem (SuperLU, and hydrolab's
    solver) and NGSolve; met only when all three were measured and each ratio is ≥ 2."""
    out = []
    for name, run in r.get("scenes", {}).get("runs", {}).items():
        ratio = run["ratio"]
        v = [ratio.get("peer superlu"), ratio.get("peer same"), ratio.get("peer ngsolve")]
        out.append(_row(f"{name}", "≥ 2× scikit-fem and NGSolve on the same grid", v,
                        all(x is not None and x >= 2.0 for x in v),
                        "scikit-fem SuperLU, scikit-fem with hydrolab's solver, NGSolve"))
    return out


def others(r: dict) -> list[dict]:
    """The slider in Voilà (median of the moves, s) and the benchmark's own wall time."""
    slider = r.get("voila")
    v = None if not slider or "median_s" not in slider else slider["median_s"] * 1e3
    return [_row("a slider move served by Voilà in Chromium, ms (median)", "≤ 100",
                 [v], v is not None and v <= 100.0, (slider or {}).get("skipped", "")),
            _row("`make bench`, NGSolve included, minutes", "< 20", [r["wall_time_s"] / 60],
                 r["wall_time_s"] < 20 * 60)]


def summary(r: dict) -> list[dict]:
    """Every target's row (see the module docstring)."""
    return work_precision(r) + scaling(r) + scenes(r) + others(r)


def _cell(values: list) -> str:
    return " / ".join("—" if v is None else f"{v:.2f}" for v in values)


def table(rows: list[dict]) -> str:
    """The Markdown table of :func:`summary`'s rows (the README quotes it)."""
    lines = ["| work | target | measured | met |", "|---|---|---|---|"]
    lines += [f"| {t['work']} | {t['target']} | {_cell(t['measured'])} | "
              f"{'yes' if t['met'] else '**no**'} |" for t in rows]
    return "\n".join(lines)
