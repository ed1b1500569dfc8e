"""Scenes: one simulation described as data (geometry, material, conditions, time grid,
probes), read from TOML and validated on load.  Nothing in a scene is evaluated as code.

A scene is a frozen :class:`Scene` holding the validated tables; :meth:`Scene.build` turns
it into a problem, a time grid and named probe points.  See ``scenes/*.toml`` and the
example notebooks for the schema in use.
"""
from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..fem.elements import CELLS, get
from ..mesh import line as line_mesh
from ..mesh import rectangle, with_facet_set, with_node_set, with_region
from ..model import Material
from ..post.probes import locate
from ..problem import CAPACITIES, Dirichlet, Flux, Problem, Traction, traction
from ..problem import timefunctions as tf
from ..solve import SCHEMES, make_scheme
from . import memory
from .outputs import check_name

_NUM = (int, float)


def _fail(where: str, message: str):
    raise ValueError(f"{where}: {message}")


def _check_keys(table: dict, where: str, required: set, optional: set) -> None:
    if not isinstance(table, dict):
        _fail(where, f"expected a table, got {type(table).__name__}")
    unknown = set(table) - required - optional
    if unknown:
        _fail(where, f"unknown key(s) {sorted(unknown)}; allowed {sorted(required | optional)}")
    missing = required - set(table)
    if missing:
        _fail(where, f"missing key(s) {sorted(missing)}")


def _number(table, key, where, low=-math.inf, high=math.inf, strict_low=False, default=None):
    v = table.get(key, default)
    ok = isinstance(v, _NUM) and not isinstance(v, bool) and math.isfinite(v)
    ok = ok and (v > low if strict_low else v >= low) and v <= high
    if not ok:
        lo = ">" if strict_low else ">="
        bounds = (f" {lo} {low}" if low > -math.inf else "") + (f" and <= {high}" if high < math.inf else "")
        _fail(f"{where}.{key}", f"{v!r} is out of range: allowed a finite number{bounds}")
    return float(v)


def _integer(table, key, where, low=1, default=None):
    v = table.get(key, default)
    if not (isinstance(v, int) and not isinstance(v, bool) and v >= low):
        _fail(f"{where}.{key}", f"{v!r} is out of range: allowed an integer >= {low}")
    return v


def _choice(table, key, where, allowed, default=None):
    v = table.get(key, default)
    if v not in allowed:
        _fail(f"{where}.{key}", f"{v!r} is out of range: allowed one of {sorted(allowed)}")
    return v


def time_function(spec, where: str):
    """A number, or a table {kind = constant|ramp|step|staircase|table, ...}."""
    if isinstance(spec, _NUM) and not isinstance(spec, bool):
        return tf.constant(_number({"value": spec}, "value", where))
    kinds = {"constant": ({"value"}, set()), "ramp": ({"value", "duration"}, {"start"}),
             "step": ({"value"}, {"start"}), "staircase": ({"increment", "interval", "count"}, set()),
             "table": ({"times", "values"}, set())}
    if not isinstance(spec, dict) or spec.get("kind") not in kinds:
        _fail(where, f"{spec!r} is out of range: allowed a number or a table with kind in "
              f"{sorted(kinds)}")
    req, opt = kinds[spec["kind"]]
    _check_keys(spec, where, req | {"kind"}, opt)
    k = spec["kind"]
    if k == "constant":
        return tf.constant(_number(spec, "value", where))
    if k == "ramp":
        return tf.ramp(_number(spec, "value", where), _number(spec, "duration", where, 0, strict_low=True),
                       _number(spec, "start", where, 0, default=0.0))
    if k == "step":
        return tf.step(_number(spec, "value", where), _number(spec, "start", where, 0, default=0.0))
    if k == "staircase":
        return tf.staircase(_number(spec, "increment", where),
                            _number(spec, "interval", where, 0, strict_low=True),
                            _integer(spec, "count", where))
    try:
        return tf.table(spec["times"], spec["values"])
    except (ValueError, TypeError) as err:
        _fail(where, str(err))


@dataclass(frozen=True)
class Scene:
    """A validated scene; ``data`` is the TOML content as nested dicts and lists."""

    data: dict
    source: str = "<dict>"
    memory_limit: float | None = None
    problem: object = field(init=False, repr=False, default=None)

    TOP = ({"name", "geometry", "material", "time"},
           {"description", "dirichlet", "traction", "flux", "initial", "probe", "output", "paper"})

    def __post_init__(self):
        _check_keys(self.data, self.source, *self.TOP)
        try:
            check_name(self.data["name"], "name")
        except ValueError as err:
            _fail(self.source, str(err))
        self.output()
        memory.check(self.data, self.source, self.memory_limit)   # before anything is built
        object.__setattr__(self, "problem", _build_problem(self.data, self.source))
        self.times(), self.probes()                           # validate the rest now
        try:
            make_scheme(self.integrator_options()["scheme"], self.integrator_options().get("theta"))
        except ValueError as err:
            _fail(f"{self.source}: time", str(err))

    @classmethod
    def from_toml(cls, path, memory_limit: float | None = None) -> "Scene":
        """Read and validate a scene file (TOML); ``memory_limit`` (bytes) as in
        :func:`hydrolab.io.memory.check`."""
        path = Path(path)
        if path.is_dir():
            raise ValueError(f"{path}: is a folder; allowed a scene file (TOML)")
        with path.open("rb") as f:
            try:
                data = tomllib.load(f)
            except tomllib.TOMLDecodeError as err:
                raise ValueError(f"{path}: not valid TOML: {err}") from None
        return cls(data, str(path), memory_limit)

    @property
    def name(self) -> str:
        return str(self.data["name"])

    def times(self) -> np.ndarray:
        """The time grid (s), ``n_steps`` steps to ``t_end``: grid = "uniform", or
        "geometric" (``hold_steps`` equal steps of ``first_step``, then sizes growing
        geometrically: diffusion spans decades of time)."""
        t = self.data["time"]
        where = f"{self.source}: time"
        _check_keys(t, where, {"t_end", "n_steps"}, {"grid", "first_step", "scheme", "capacity",
                                                     "theta", "hold_steps"})
        t_end = _number(t, "t_end", where, 0, strict_low=True)
        n = _integer(t, "n_steps", where)
        grid = _choice(t, "grid", where, {"uniform", "geometric"}, "uniform")
        _choice(t, "scheme", where, set(SCHEMES), "bdf2")
        _choice(t, "capacity", where, set(CAPACITIES), "consistent")
        if grid == "uniform":
            return np.linspace(0.0, t_end, n + 1)
        first = _number(t, "first_step", where, 0, high=t_end, strict_low=True)
        hold = _integer(t, "hold_steps", where, low=0, default=0)
        if hold >= n or hold * first >= t_end:
            _fail(f"{where}.hold_steps", f"{hold} is out of range: allowed hold_steps < n_steps "
                  "and hold_steps * first_step < t_end")
        head = first * np.arange(hold + 1)
        tail = np.geomspace(max(hold, 1) * first, t_end, n - hold + (hold > 0))[(hold > 0):]
        return np.concatenate([head, tail]) if hold else np.concatenate([[0.0], tail])

    def integrator_options(self) -> dict:
        t = self.data["time"]
        opts = {"scheme": t.get("scheme", "bdf2"), "capacity": t.get("capacity", "consistent")}
        if "theta" in t:
            opts["theta"] = _number(t, "theta", f"{self.source}: time", 0, 1)
        return opts

    def probes(self) -> dict:
        """Probe name -> point (dim,) in m."""
        out = {}
        for k, p in enumerate(self.data.get("probe", [])):
            where = f"{self.source}: probe[{k}]"
            _check_keys(p, where, {"name", "x"}, {"y"})
            point = [_number(p, "x", where)] + ([_number(p, "y", where)] if "y" in p else [])
            if len(point) != self.problem.mesh.dim:
                _fail(where, f"{len(point)} coordinate(s) given, allowed {self.problem.mesh.dim}")
            if str(p["name"]) in out:
                _fail(where, f"name {p['name']!r} is given to two probes; allowed one name a probe")
            out[str(p["name"])] = np.array(point)
        if out:
            _locate_all(self.problem, np.array(list(out.values())), self.source)
        return out

    def output(self) -> dict:
        """{"every": keep every k-th step in the results (the last is always kept)}."""
        o = self.data.get("output", {})
        where = f"{self.source}: output"
        _check_keys(o, where, set(), {"every"})
        return {"every": _integer(o, "every", where, default=1)}


def _locate_all(problem, points, where):
    """Refuse probes outside the mesh on load."""
    try:
        locate(problem.mesh, problem.element, points)
    except ValueError as err:
        _fail(f"{where}: probe", str(err))


def _material(data, where) -> Material:
    m = data["material"]
    _check_keys(m, f"{where}: material", set(), {"E", "nu", "D", "c0", "T", "R", "convention",
                                                "plane"})
    kwargs = {k: v for k, v in m.items() if k != "plane"}
    try:
        return Material(**kwargs)
    except (ValueError, TypeError) as err:
        _fail(f"{where}: material", str(err))


def _mesh(data, where):
    g = data["geometry"]
    w = f"{where}: geometry"
    kind = _choice(g, "kind", w, {"line", "rectangle"})
    if kind == "line":
        _check_keys(g, w, {"kind", "length", "n_el"}, {"element"})
        el = get(_choice(g, "element", w, set(CELLS[1]), "line2"))
        return line_mesh(_number(g, "length", w, 0, strict_low=True), _integer(g, "n_el", w),
                         el.order), el
    _check_keys(g, w, {"kind", "lx", "ly", "nx", "ny"}, {"element", "grading", "node_sets",
                                                        "regions"})
    el = get(_choice(g, "element", w, set(CELLS[2]), "q4"))
    mesh = rectangle(_number(g, "lx", w, 0, strict_low=True), _number(g, "ly", w, 0, strict_low=True),
                     _integer(g, "nx", w), _integer(g, "ny", w), el.name, g.get("grading"))
    for k, ns in enumerate(g.get("node_sets", [])):
        wk = f"{w}.node_sets[{k}]"
        _check_keys(ns, wk, {"name", "box"}, {"side"})
        try:
            if "side" in ns:      # facets of that side inside the box: a boundary for loads
                mesh = with_facet_set(mesh, ns["name"], ns["side"], _box(ns["box"], f"{wk}.box"))
            else:
                mesh = with_node_set(mesh, ns["name"], _box(ns["box"], f"{wk}.box"))
        except ValueError as err:
            _fail(wk, str(err))
    for k, rg in enumerate(g.get("regions", [])):
        _check_keys(rg, f"{w}.regions[{k}]", {"name", "box"}, set())
        try:
            mesh = with_region(mesh, rg["name"], _box(rg["box"], f"{w}.regions[{k}].box"))
        except ValueError as err:
            _fail(f"{w}.regions[{k}]", str(err))
    return mesh, el


def _box(box, where):
    """[xmin, xmax, ymin, ymax] (m) -> a predicate on points (n, 2), with a 1e-12 m margin."""
    if not (isinstance(box, list) and len(box) == 4 and all(isinstance(v, _NUM) for v in box)
            and box[0] <= box[1] and box[2] <= box[3]):
        _fail(where, f"{box!r} is out of range: allowed [xmin, xmax, ymin, ymax] with min <= max")
    e = 1e-12
    return lambda p: ((p[:, 0] >= box[0] - e) & (p[:, 0] <= box[1] + e)
                      & (p[:, 1] >= box[2] - e) & (p[:, 1] <= box[3] + e))


def _conditions(data, where, dim):
    fields = {"u", "c"} if dim == 1 else {"ux", "uy", "c"}
    dirichlet, tractions, fluxes = [], [], []
    for k, d in enumerate(data.get("dirichlet", [])):
        w = f"{where}: dirichlet[{k}]"
        _check_keys(d, w, {"field", "boundary", "value"}, set())
        dirichlet.append(Dirichlet(_choice(d, "field", w, fields), str(d["boundary"]),
                                   time_function(d["value"], f"{w}.value")))
    for k, d in enumerate(data.get("traction", [])):
        w = f"{where}: traction[{k}]"
        if dim == 1:
            _check_keys(d, w, {"boundary", "value"}, set())
            tractions.append(Traction(str(d["boundary"]), time_function(d["value"], f"{w}.value")))
        else:
            _check_keys(d, w, {"boundary"}, {"tx", "ty"})
            tractions.append(traction(str(d["boundary"]), time_function(d.get("tx", 0.0), f"{w}.tx"),
                                      time_function(d.get("ty", 0.0), f"{w}.ty")))
    for k, d in enumerate(data.get("flux", [])):
        w = f"{where}: flux[{k}]"
        _check_keys(d, w, {"boundary", "value"}, set())
        q = time_function(d["value"], f"{w}.value")
        fluxes.append(Flux(str(d["boundary"]), q))
    return tuple(dirichlet), tuple(tractions), tuple(fluxes)


def _initial(data, where, mesh):
    """A number, or {"regions": [{name, c}, ...]}: values per cell region (see
    :meth:`Problem.initial_concentration` for how nodes on region borders are set)."""
    ini = data.get("initial", {})
    w = f"{where}: initial"
    _check_keys(ini, w, set(), {"c", "regions"})
    if "regions" not in ini:
        return _number(ini, "c", w, default=0.0)
    if "c" in ini:
        _fail(w, "give either c or regions (cells outside every region start at 0)")
    values = {}
    for k, r in enumerate(ini["regions"]):
        _check_keys(r, f"{w}.regions[{k}]", {"name", "c"}, set())
        values[str(r["name"])] = _number(r, "c", f"{w}.regions[{k}]")
    bad = [n for n in values if n not in mesh.regions]
    if bad:
        _fail(w, f"regions {bad} out of range: allowed {sorted(mesh.regions)}")
    return values


def _build_problem(data, where):
    mat = _material(data, where)
    mesh, el = _mesh(data, where)
    dirichlet, tractions, fluxes = _conditions(data, where, mesh.dim)
    initial = _initial(data, where, mesh)
    plane = None
    if mesh.dim == 2:
        plane = _choice(data["material"], "plane", f"{where}: material", {"strain", "stress"},
                        "strain")
    try:
        return Problem(mesh, el, mat, dirichlet, tractions, fluxes, initial, plane)
    except ValueError as err:
        _fail(where, str(err))
