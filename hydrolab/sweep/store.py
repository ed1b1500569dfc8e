"""Where a sweep's results live: one Zarr folder (format 2) holding one labelled dataset,
one dimension per swept parameter, each point in its own chunk.

The dataset is created in full before the first run (every value NaN, every ``status``
0 = pending), so it can be opened with :func:`xarray.open_zarr` at any moment, also while
the sweep runs.  A finished point is written chunk by chunk, its ``status`` (1 = ok,
2 = failed) last: a point whose status is still 0 is recomputed on resume, so a client
killed in the middle of a write loses at most the point it was writing.  ``session`` says
which call of the sweep computed a point; ``wall_time`` is the run's own time (s).
"""
from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
from ..errors import InputError

PENDING, OK, FAILED = 0, 1, 2
MESSAGE = 300                      # characters of a failure message kept


def sweep_key(sweep) -> str:
    """A digest of what defines the results: the scene, the parameters, combine, outputs."""
    what = {"scene": sweep.scene, "parameters": [(p.path, list(p.values)) for p in sweep.parameters],
            "combine": sweep.combine, "outputs": [o.__dict__ for o in sweep.outputs]}
    return hashlib.sha256(json.dumps(what, sort_keys=True, default=str).encode()).hexdigest()


def _template(sweep, times: np.ndarray | None, version: str):
    import xarray as xr
    dims, shape = sweep.dims(), sweep.shape()
    coords = ({p.dim: list(p.values) for p in sweep.parameters} if sweep.combine == "product"
              else {p.dim: ("point", list(p.values)) for p in sweep.parameters})
    data = {"status": (dims, np.zeros(shape, "i1")), "session": (dims, np.zeros(shape, "i4")),
            "wall_time": (dims, np.full(shape, np.nan)),
            "message": (dims, np.full(shape, "", dtype=f"<U{MESSAGE}"))}
    for o in sweep.outputs:
        for name in o.names():
            data[name] = ((*dims, "time"), np.full(shape + (times.size,), np.nan)) \
                if o.kind == "history" else (dims, np.full(shape, np.nan))
    if times is not None:
        coords["time"] = times
    attrs = {"scene": json.dumps(sweep.scene, default=str), "scene_path": sweep.scene_path,
             "hydrolab_version": version, "sweep_key": sweep_key(sweep), "sessions": 0,
             "status_codes": "0 pending, 1 ok, 2 failed"}
    return xr.Dataset(data, coords=coords, attrs=attrs)


def check_store_path(path: Path) -> None:
    """Refuse, naming it, a ``store`` that is not free for a new sweep store nor a sweep store
    already (to resume): a symbolic link, a file, or a folder holding anything else.  Nothing
    is ever deleted or written through a link."""
    if path.is_symlink():
        raise InputError(f"store = {path}: a symbolic link; allowed a new folder, an empty one, "
                         "or this sweep's store (to resume it)")
    if path.exists() and not path.is_dir():
        raise InputError(f"store = {path}: exists and is a file; allowed a new folder, an empty "
                         "one, or this sweep's store (to resume it)")
    if path.is_dir() and not (path / ".zgroup").exists() and any(path.iterdir()):
        n = sum(1 for _ in path.iterdir())
        raise InputError(f"store = {path}: a folder of {n} entries that is not a sweep store "
                         "(its contents would be lost); allowed a new folder, an empty one, or "
                         "this sweep's store (to resume it)")


class Store:
    """The Zarr folder ``path`` of ``sweep``: created on first use, reopened after."""

    def __init__(self, sweep, times: np.ndarray | None, version: str):
        import zarr
        self.path, self.sweep = Path(sweep.store), sweep
        check_store_path(self.path)
        if not (self.path / ".zgroup").exists():
            ds = _template(sweep, times, version)
            chunks = {v: {"chunks": (1,) * len(sweep.dims()) + ds[v].shape[len(sweep.dims()):]}
                      for v in ds.data_vars}
            self.path.parent.mkdir(parents=True, exist_ok=True)
            ds.to_zarr(self.path, mode="w", encoding=chunks, zarr_format=2, consolidated=True)
        self.group = zarr.open_group(str(self.path), mode="r+", zarr_format=2)
        if self.group.attrs.get("sweep_key") != sweep_key(sweep):
            raise InputError(f"store = {self.path} holds another sweep (its scene, parameters or "
                             "outputs differ); allowed: the same sweep, to resume it, or a new store")

    def pending(self) -> list[tuple]:
        """Index tuples of the points not yet finished, in C order."""
        return [tuple(int(i) for i in ix) for ix in np.argwhere(self.group["status"][...] == PENDING)]

    def start_session(self) -> int:
        """Count a new call of the sweep; its number marks the points it computes."""
        import zarr
        n = int(self.group.attrs["sessions"]) + 1
        self.group.attrs["sessions"] = n
        zarr.consolidate_metadata(str(self.path), zarr_format=2)
        return n

    def write(self, index: tuple, result: dict, session: int) -> None:
        """One finished point (:func:`~hydrolab.sweep.task.run_point`), status last."""
        g = self.group
        for name, value in result["values"].items():
            g[name][index] = value
        g["wall_time"][index] = result["wall"]
        g["message"][index] = result["message"][:MESSAGE]
        g["session"][index] = session
        g["status"][index] = OK if result["status"] == "ok" else FAILED

    def dataset(self):
        """The results as an :class:`xarray.Dataset` (lazily read)."""
        import xarray as xr
        return xr.open_zarr(self.path, consolidated=True)


__all__ = ["FAILED", "OK", "PENDING", "Store", "sweep_key"]
