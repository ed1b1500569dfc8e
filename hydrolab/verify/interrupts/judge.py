"""Whether the results survived a trial: a run's set of files whole (the previous one or the
complete new one), a sweep's store readable with every finished point's output."""
from __future__ import annotations

from pathlib import Path


def snapshot(folder: Path) -> dict:
    """Every file below ``folder/out`` (or the sweep's folder): name -> bytes."""
    out = folder / "out"
    return {p.relative_to(out).as_posix(): p.read_bytes() for p in sorted(out.rglob("*"))
            if p.is_file()} if out.exists() else {}


def run_set_whole(folder: Path, before: dict) -> str:
    """'previous' or 'new' when the result set is one whole set, else what is wrong."""
    import meshio
    import numpy as np
    now = snapshot(folder)
    left = [n for n in now if n.startswith(".")]
    if left:
        return f"left behind: {left}"
    if now == before:
        return "previous"
    if sorted(now) != sorted(before):
        return f"files {sorted(now)} instead of {sorted(before)}"
    out = folder / "out"
    npz = next(out.glob("*.npz"))
    with np.load(npz) as z, meshio.xdmf.TimeSeriesReader(str(npz.with_suffix(".xdmf"))) as r:
        r.read_points_cells()
        if r.num_steps != z["times"].size:
            return "mixed: the xdmf and the npz hold different levels"
        t, data, _ = r.read_data(r.num_steps - 1)
        if not np.array_equal(data["c"], z["c"][-1]):
            return "mixed: the h5 and the npz differ"
    changed = [n for n in now if now[n] != before[n]]
    return "new" if changed else "previous"


def sweep_whole(folder: Path) -> str:
    import numpy as np
    import xarray as xr
    store = folder / "runs.zarr"
    if not store.exists():
        return "previous"
    ds = xr.open_zarr(store, consolidated=True).load()
    done = ds["status"].values == 1
    if not np.isfinite(ds["final_base_c"].values[done]).all():
        return "a point marked done without its output"
    return f"{int(done.sum())} of {done.size} points stored"
