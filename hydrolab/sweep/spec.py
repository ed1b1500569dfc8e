"""A sweep described as data: the scene, the parameters to vary, how they combine, the
outputs to keep and where they go, read from TOML and validated on load (nothing in a sweep
is evaluated as code).

A parameter is a path into the scene's tables (``material.E``, ``geometry.nx``,
``time.n_steps``, ``model``, ``dirichlet[2].value``) with its ``values``, a ``range``
(``start``, ``stop``, ``num``: evenly spaced, both ends included) or a ``logrange`` (the same,
spaced evenly in log).  ``combine = "product"`` (default) runs every combination, one
dimension per parameter; ``"zip"`` runs the i-th values together, one dimension ``point``.
"""
from __future__ import annotations

import copy
import re
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from ..errors import InputError
from .store import check_store_path

OUTPUT_KINDS = ("history", "final", "peak", "settle", "error")
FIELDS = ("c", "u")
TOKEN = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)(?:\[(\d+)\])?$")


@dataclass(frozen=True)
class Parameter:
    """One swept scene entry: ``path`` and its ``values`` (a tuple of numbers or strings)."""

    path: str
    values: tuple

    @property
    def dim(self) -> str:
        """The dataset dimension named after the path (``material.E`` -> ``material_E``)."""
        return re.sub(r"[^A-Za-z0-9_]", "_", self.path).strip("_")


@dataclass(frozen=True)
class Output:
    """What to keep of each run: ``kind`` in :data:`OUTPUT_KINDS`; ``probe`` and ``field``
    for history, final, peak and settle (the first time the probe's value has covered
    ``fraction`` of its way from the start to the end, s); ``case`` (a gallery case) for
    error."""

    kind: str
    probe: str = ""
    field: str = "c"
    case: str = ""
    fraction: float = 0.9

    def names(self) -> tuple:
        """The dataset variables this output fills."""
        base = f"{self.probe}_{self.field}"
        return {"history": (f"history_{base}",), "final": (f"final_{base}",),
                "peak": (f"peak_{base}", f"peak_time_{base}"), "settle": (f"settle_{base}",),
                "error": ("error_c", "error_plate")}[self.kind]


@dataclass(frozen=True)
class Sweep:
    """A validated sweep: the scene's tables and path, the parameters, ``combine``, the
    outputs, the store (a Zarr folder) and the points per task (``batch``)."""

    scene: dict
    scene_path: str
    parameters: tuple
    combine: str
    outputs: tuple
    store: str
    batch: int = 1
    source: str = "<dict>"

    def shape(self) -> tuple:
        """Points along each dimension: one per parameter (product) or (n,) (zip)."""
        sizes = tuple(len(p.values) for p in self.parameters)
        return sizes if self.combine == "product" else (sizes[0],)

    def dims(self) -> tuple:
        return tuple(p.dim for p in self.parameters) if self.combine == "product" else ("point",)

    def point(self, index: tuple) -> tuple:
        """((path, value), ...) of the run at ``index`` (one entry per dimension)."""
        picks = index if self.combine == "product" else tuple(index) * len(self.parameters)
        return tuple((p.path, p.values[int(k)]) for p, k in zip(self.parameters, picks))

    def points(self) -> list[tuple]:
        """[(index tuple, ((path, value), ...)), ...] in C order: the sweep's every run."""
        return [(index, self.point(index)) for index in np.ndindex(*self.shape())]


def _fail(where: str, message: str):
    raise InputError(f"{where}: {message}")


def _values(p: dict, where: str) -> tuple:
    given = [k for k in ("values", "range", "logrange") if k in p]
    if len(given) != 1:
        _fail(where, f"{' and '.join(given) or 'none'} given; allowed one of values, range, logrange")
    if "values" in p:
        v = p["values"]
        if not (isinstance(v, list) and v and all(isinstance(x, (int, float, str)) and not isinstance(x, bool) for x in v)):
            _fail(f"{where}.values", f"{v!r} is out of range: allowed a non-empty list of numbers or strings")
        return tuple(v)
    r = p[given[0]]
    if not (isinstance(r, dict) and set(r) == {"start", "stop", "num"} and isinstance(r["num"], int)
            and r["num"] >= 1 and all(isinstance(r[k], (int, float)) for k in ("start", "stop"))):
        _fail(f"{where}.{given[0]}", f"{r!r} is out of range: allowed {{start, stop, num}} with num >= 1")
    if given[0] == "logrange":
        if r["start"] <= 0 or r["stop"] <= 0:
            _fail(f"{where}.logrange", f"start, stop = {r['start']}, {r['stop']}: allowed > 0")
        return tuple(float(x) for x in np.geomspace(r["start"], r["stop"], r["num"]))
    return tuple(float(x) for x in np.linspace(r["start"], r["stop"], r["num"]))


def set_path(data: dict, path: str, value) -> None:
    """Set ``path`` (``table.key``, ``list[k].key``, ...) in the nested scene tables ``data``:
    every container on the way must exist; the last key may be new in a table."""
    node, tokens = data, path.split(".")
    for j, token in enumerate(tokens):
        m = TOKEN.match(token)
        if not m:
            _fail(f"parameter {path!r}", f"{token!r} is out of range: allowed name or name[k]")
        key, k = m.group(1), m.group(2)
        last = j == len(tokens) - 1 and k is None
        if last:
            if not isinstance(node, dict):
                _fail(f"parameter {path!r}", f"{key!r} is not in a table")
            node[key] = value
            return
        if not isinstance(node, dict) or key not in node:
            _fail(f"parameter {path!r}", f"{key!r} is not in the scene; allowed one of "
                  f"{sorted(node) if isinstance(node, dict) else []}")
        node = node[key]
        if k is not None:
            if not isinstance(node, list) or int(k) >= len(node):
                _fail(f"parameter {path!r}", f"{key}[{k}] is out of range: the scene has "
                      f"{len(node) if isinstance(node, list) else 0}")
            if j == len(tokens) - 1:
                node[int(k)] = value
                return
            node = node[int(k)]


def with_point(scene: dict, point: tuple) -> dict:
    """A copy of the scene tables ``scene`` with ``point`` ((path, value), ...) set."""
    data = copy.deepcopy(scene)
    for path, value in point:
        set_path(data, path, value)
    return data


def output_of(o: dict, where: str) -> Output:
    """The :class:`Output` of one [[output]] table (``where`` names it in a refusal)."""
    allowed = {"kind", "probe", "field", "case", "fraction"}
    if not isinstance(o, dict) or o.get("kind") not in OUTPUT_KINDS or set(o) - allowed:
        _fail(where, f"{o!r} is out of range: allowed kind in {OUTPUT_KINDS} with probe, field, "
              "case, fraction")
    if o["kind"] == "error":
        return Output("error", case=str(o.get("case", "")))
    if o.get("field", "c") not in FIELDS or "probe" not in o:
        _fail(where, f"{o!r}: allowed a probe name and field in {FIELDS}")
    fraction = o.get("fraction", 0.9)
    if not (isinstance(fraction, float) and 0 < fraction < 1):
        _fail(f"{where}.fraction", f"{fraction!r} is out of range: allowed 0 < fraction < 1")
    return Output(o["kind"], str(o["probe"]), o.get("field", "c"), fraction=fraction)


def from_dict(data: dict, source: str = "<dict>", base: Path | None = None) -> Sweep:
    """The :class:`Sweep` of a sweep's tables; ``scene`` and ``store`` relative to ``base``."""
    allowed = {"scene", "parameter", "output", "store", "combine", "batch"}
    if set(data) - allowed or not {"scene", "parameter", "output", "store"} <= set(data):
        _fail(source, f"keys {sorted(data)}: allowed {sorted(allowed)} with scene, parameter, output, store")
    base = base or Path(".")
    scene_path = (base / str(data["scene"])).resolve()
    with scene_path.open("rb") as f:
        scene = tomllib.load(f)
    params = tuple(Parameter(str(p.get("path")), _values(p, f"{source}: parameter[{k}]"))
                   for k, p in enumerate(data["parameter"]))
    combine = data.get("combine", "product")
    if combine not in ("product", "zip") or not params:
        _fail(source, f"combine = {combine!r} with {len(params)} parameter(s): allowed product or zip, >= 1")
    if combine == "zip" and len({len(p.values) for p in params}) != 1:
        _fail(source, "combine = 'zip': the parameters have different lengths; allowed equal lengths")
    for p in params:
        set_path(copy.deepcopy(scene), p.path, p.values[0])       # the path exists
    batch = data.get("batch", 1)
    if not (isinstance(batch, int) and batch >= 1):
        _fail(f"{source}: batch", f"{batch!r} is out of range: allowed an integer >= 1")
    outputs = tuple(output_of(o, f"{source}: output[{k}]") for k, o in enumerate(data["output"]))
    probes = sorted(str(p.get("name")) for p in scene.get("probe", []) if isinstance(p, dict))
    for k, o in enumerate(outputs):
        if o.kind != "error" and o.probe not in probes:
            _fail(f"{source}: output[{k}].probe", f"{o.probe!r} is out of range: allowed one "
                  f"of the scene's probes {probes}")
    store = Path(str(data["store"]))
    store = store if store.is_absolute() else base / store
    check_store_path(store)                            # before any work, not at the first write
    return Sweep(scene, str(scene_path), params, combine, outputs, str(store.resolve()), batch,
                 source)


def from_toml(path) -> Sweep:
    """Read and validate a sweep file; its ``scene`` and ``store`` are relative to it."""
    path = Path(path)
    with path.open("rb") as f:
        try:
            data = tomllib.load(f)
        except tomllib.TOMLDecodeError as err:
            raise InputError(f"{path}: not valid TOML: {err}") from None
    return from_dict(data, str(path), path.parent)


__all__ = ["Output", "Parameter", "Sweep", "from_dict", "from_toml", "output_of", "set_path",
           "with_point"]
