"""Scenes: one simulation described as data (geometry, material, conditions, time grid,
probes), read from TOML and validated on load.  Nothing in a scene is evaluated as code.

A scene is a frozen :class:`Scene` holding the validated tables; :meth:`Scene.build` turns
it into a problem, a time grid and named probe points.  See ``scenes/*.toml`` and the
example notebooks for the schema in use.
"""
from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..fem.elements import CELLS, DEFAULT, get
from ..mesh import line as line_mesh
from ..mesh import distorted, quarter_disc, rectangle, with_facet_set, with_node_set, with_region
from ..model import Material
from ..post.probes import locate
from ..problem import CAPACITIES, Boxes, Problem, Projected
from ..problem.problem import INITIAL_EQUILIBRIA
from ..problem.ladder import MODELS
from ..solve import SCHEMES, make_scheme, time_grid
from ..solve.stepping import DEFAULT_SCHEME
from ..solve.integrate import JUMPS, check_scheme_for_model
from . import memory, workload
from .outputs import check_name
from .scene_conditions import conditions, membranes, plates, pressures
from .tables import NUM, check_keys, choice, fail, integer, number
from ..errors import InputError

#: the scenes shipped with the project (the repository's ``scenes/`` folder)
SCENES = Path(__file__).resolve().parents[2] / "scenes"


@dataclass(frozen=True)
class Scene:
    """A validated scene; ``data`` is the TOML content as nested dicts and lists."""

    data: dict
    source: str = "<dict>"
    memory_limit: float | None = None
    time_limit: float | None = None
    problem: object = field(init=False, repr=False, default=None)

    TOP = ({"name", "geometry", "material", "time"},
           {"description", "dirichlet", "traction", "flux", "initial", "probe", "output", "paper",
            "model", "plate", "pressure", "membrane"})

    def __post_init__(self):
        check_keys(self.data, self.source, *self.TOP)
        try:
            check_name(self.data["name"], "name")
        except InputError as err:
            fail(self.source, str(err))
        self.output()
        memory.check(self.data, self.source, self.memory_limit)   # before anything is built
        workload.check(self.source, workload.seconds(self.data), self.time_limit)
        object.__setattr__(self, "problem", _build_problem(self.data, self.source))
        self.times(), self.probes()                           # validate the rest now
        opts = self.integrator_options()
        try:
            check_scheme_for_model(make_scheme(opts["scheme"], opts.get("theta")), self.problem.model)
        except InputError as err:
            fail(f"{self.source}: time", str(err))

    @classmethod
    def from_toml(cls, path, memory_limit: float | None = None,
                  time_limit: float | None = None) -> "Scene":
        """Read and validate a scene file (TOML); ``memory_limit`` (bytes) as in
        :func:`hydrolab.io.memory.check`, ``time_limit`` (s of one core, None: none) as in
        :func:`hydrolab.io.workload.check`."""
        path = Path(path)
        if path.is_dir():
            raise InputError(f"{path}: is a folder; allowed a scene file (TOML)")
        with path.open("rb") as f:
            try:
                data = tomllib.load(f)
            except tomllib.TOMLDecodeError as err:
                raise InputError(f"{path}: not valid TOML: {err}") from None
            except UnicodeDecodeError as err:
                raise InputError(f"{path}: not UTF-8 text (byte {err.start} is {err.object[err.start]:#04x}); "
                                 "allowed a TOML file in UTF-8 (save it as UTF-8)") from None
        return cls(data, str(path), memory_limit, time_limit)

    @property
    def name(self) -> str:
        return str(self.data["name"])

    def times(self) -> np.ndarray:
        """The time grid (s), ``n_steps`` steps to ``t_end``: grid = "uniform", or
        "geometric" (``hold_steps`` equal steps of ``first_step``, then sizes growing
        geometrically: diffusion spans decades of time)."""
        t = self.data["time"]
        where = f"{self.source}: time"
        check_keys(t, where, {"t_end", "n_steps"}, {"grid", "first_step", "scheme", "capacity",
                                                     "theta", "hold_steps", "jump"})
        t_end = number(t, "t_end", where, 0, strict_low=True)
        n = integer(t, "n_steps", where)
        grid = choice(t, "grid", where, {"uniform", "geometric"}, "uniform")
        choice(t, "scheme", where, set(SCHEMES), DEFAULT_SCHEME)
        choice(t, "capacity", where, set(CAPACITIES), "consistent")
        choice(t, "jump", where, set(JUMPS), "undrained")
        if grid == "uniform":
            return time_grid(t_end, n)
        first = number(t, "first_step", where, 0, high=t_end, strict_low=True)
        hold = integer(t, "hold_steps", where, low=0, default=0)
        if hold >= n or hold * first >= t_end:
            fail(f"{where}.hold_steps", f"{hold} is out of range: allowed hold_steps < n_steps "
                  "and hold_steps * first_step < t_end")
        return time_grid(t_end, n, first, hold)

    def integrator_options(self) -> dict:
        t = self.data["time"]
        opts = {"scheme": t.get("scheme", DEFAULT_SCHEME), "capacity": t.get("capacity", "consistent"),
                "jump": t.get("jump", "undrained")}
        if "theta" in t:
            opts["theta"] = number(t, "theta", f"{self.source}: time", 0, 1)
        return opts

    def probes(self) -> dict:
        """Probe name -> point (dim,) in m."""
        out = {}
        for k, p in enumerate(self.data.get("probe", [])):
            where = f"{self.source}: probe[{k}]"
            check_keys(p, where, {"name", "x"}, {"y"})
            point = [number(p, "x", where)] + ([number(p, "y", where)] if "y" in p else [])
            if len(point) != self.problem.mesh.dim:
                fail(where, f"{len(point)} coordinate(s) given, allowed {self.problem.mesh.dim}")
            if str(p["name"]) in out:
                fail(where, f"name {p['name']!r} is given to two probes; allowed one name a probe")
            out[str(p["name"])] = np.array(point)
        if out:
            _locate_all(self.problem, np.array(list(out.values())), self.source)
        return out

    def output(self) -> dict:
        """{"every": keep every k-th step in the results (the last is always kept)}."""
        o = self.data.get("output", {})
        where = f"{self.source}: output"
        check_keys(o, where, set(), {"every"})
        return {"every": integer(o, "every", where, default=1)}


def _locate_all(problem, points, where):
    """Refuse probes outside the mesh on load."""
    try:
        locate(problem.mesh, problem.element, points)
    except InputError as err:
        fail(f"{where}: probe", str(err))


def _material(data, where) -> Material:
    m = data["material"]
    check_keys(m, f"{where}: material", set(), {"E", "nu", "D", "c0", "T", "R", "convention",
                                                "plane"})
    kwargs = {k: v for k, v in m.items() if k != "plane"}
    try:
        return Material(**kwargs)
    except (InputError, TypeError) as err:
        fail(f"{where}: material", str(err))


def _mesh(data, where):
    g = data["geometry"]
    w = f"{where}: geometry"
    kind = choice(g, "kind", w, {"line", "rectangle", "quarter_disc"})
    if kind == "quarter_disc":        # boundaries "axis" (x = 0), "equator" (y = 0), "surface"
        check_keys(g, w, {"kind", "radius", "n"}, {"element"})
        el = get(choice(g, "element", w, set(CELLS[2]), DEFAULT[2]))
        return quarter_disc(number(g, "radius", w, 0, strict_low=True), integer(g, "n", w),
                            el.name), el
    if kind == "line":
        check_keys(g, w, {"kind", "length", "n_el"}, {"element"})
        el = get(choice(g, "element", w, set(CELLS[1]), DEFAULT[1]))
        return line_mesh(number(g, "length", w, 0, strict_low=True), integer(g, "n_el", w),
                         el.order), el
    check_keys(g, w, {"kind", "lx", "ly", "nx", "ny"}, {"element", "grading", "node_sets",
                                                        "regions", "distort"})
    el = get(choice(g, "element", w, set(CELLS[2]), DEFAULT[2]))
    mesh = rectangle(number(g, "lx", w, 0, strict_low=True), number(g, "ly", w, 0, strict_low=True),
                     integer(g, "nx", w), integer(g, "ny", w), el.name, g.get("grading"))
    if "distort" in g:                # interior nodes moved, sides kept (hydrolab.mesh.distorted)
        try:
            mesh = distorted(mesh, number(g, "distort", w, 0))
        except InputError as err:
            fail(f"{w}.distort", str(err))
    for k, ns in enumerate(g.get("node_sets", [])):
        wk = f"{w}.node_sets[{k}]"
        check_keys(ns, wk, {"name", "box"}, {"side"})
        try:
            if "side" in ns:      # facets of that side inside the box: a boundary for loads
                mesh = with_facet_set(mesh, ns["name"], ns["side"], _box(ns["box"], f"{wk}.box"))
            else:
                mesh = with_node_set(mesh, ns["name"], _box(ns["box"], f"{wk}.box"))
        except InputError as err:
            fail(wk, str(err))
    for k, rg in enumerate(g.get("regions", [])):
        check_keys(rg, f"{w}.regions[{k}]", {"name", "box"}, set())
        try:
            mesh = with_region(mesh, rg["name"], _box(rg["box"], f"{w}.regions[{k}].box"))
        except InputError as err:
            fail(f"{w}.regions[{k}]", str(err))
    return mesh, el


def _box(box, where):
    """[xmin, xmax, ymin, ymax] (m) -> a predicate on points (n, 2), with a 1e-12 m margin."""
    if not (isinstance(box, list) and len(box) == 4 and all(isinstance(v, NUM) for v in box)
            and box[0] <= box[1] and box[2] <= box[3]):
        fail(where, f"{box!r} is out of range: allowed [xmin, xmax, ymin, ymax] with min <= max")
    e = 1e-12
    return lambda p: ((p[:, 0] >= box[0] - e) & (p[:, 0] <= box[1] + e)
                      & (p[:, 1] >= box[2] - e) & (p[:, 1] <= box[3] + e))


def _initial(data, where, mesh):
    """A number; {"boxes": [{box, c}, ...]}: values in boxes, projected so that ∫c does not
    depend on the mesh (:class:`~hydrolab.problem.Projected`); or {"regions": [{name, c},
    ...]}: values per cell region (see :meth:`Problem.initial_concentration`)."""
    ini = data.get("initial", {})
    w = f"{where}: initial"
    check_keys(ini, w, set(), {"c", "regions", "boxes", "equilibrium"})
    given = [k for k in ("c", "regions", "boxes") if k in ini]
    if len(given) > 1:
        fail(w, f"{' and '.join(given)} given; allowed one of c, regions, boxes")
    if "boxes" in ini:
        return _boxes(ini["boxes"], w, mesh.dim)
    if "regions" not in ini:
        return number(ini, "c", w, default=0.0)
    values = {}
    for k, r in enumerate(ini["regions"]):
        check_keys(r, f"{w}.regions[{k}]", {"name", "c"}, set())
        values[str(r["name"])] = number(r, "c", f"{w}.regions[{k}]")
    bad = [n for n in values if n not in mesh.regions]
    if bad:
        fail(w, f"regions {bad} out of range: allowed {sorted(mesh.regions)}")
    return values


def _boxes(entries, where, dim):
    """[{box = [x0, x1(, y0, y1)], c}, ...] -> a :class:`Projected` :class:`Boxes`."""
    if not (isinstance(entries, list) and entries):
        fail(f"{where}.boxes", f"{entries!r} is out of range: allowed a non-empty list")
    boxes, values = [], []
    for k, b in enumerate(entries):
        wk = f"{where}.boxes[{k}]"
        check_keys(b, wk, {"box", "c"}, set())
        box = b["box"]
        if not (isinstance(box, list) and len(box) == 2 * dim
                and all(isinstance(v, NUM) for v in box)):
            fail(f"{wk}.box", f"{box!r} is out of range: allowed {2 * dim} numbers (m)")
        boxes.append(tuple(float(v) for v in box))
        values.append(number(b, "c", wk))
    try:
        return Projected(Boxes(tuple(boxes), tuple(values)))
    except InputError as err:
        fail(where, str(err))


def _build_problem(data, where):
    mat = _material(data, where)
    mesh, el = _mesh(data, where)
    dirichlet, tractions, fluxes = conditions(data, where, mesh.dim)
    initial = _initial(data, where, mesh)
    plane = None
    if mesh.dim == 1 and "plane" in data.get("material", {}):
        fail(f"{where}: material", f"plane = {data['material']['plane']!r} is out of range "
             "for a 1D geometry (a layer in uniaxial strain): allowed no plane; use a 2D "
             "geometry for plane strain, plane stress or axisymmetry")
    if mesh.dim == 2:
        plane = choice(data["material"], "plane", f"{where}: material",
                       {"strain", "stress", "axisymmetric"}, "strain")
    model = choice(data, "model", where, set(MODELS), "linear")
    start = choice(data.get("initial", {}), "equilibrium", f"{where}: initial",
                   set(INITIAL_EQUILIBRIA), "drained")
    try:
        return Problem(mesh, el, mat, dirichlet, tractions, fluxes, initial, plane, model=model,
                       initial_equilibrium=start,
                       plates=plates(data, where, mesh.dim),
                       pressures=pressures(data, where, mesh.dim),
                       membranes=membranes(data, where))
    except InputError as err:
        fail(where, str(err))
