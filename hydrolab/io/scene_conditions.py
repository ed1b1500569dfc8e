"""The conditions of a scene: time functions, Dirichlet values, tractions, fluxes and rigid
plates, read from its tables and validated (nothing in a scene is evaluated as code)."""
from __future__ import annotations

from ..problem import Dirichlet, Flux, Membrane, Pressure, Traction, plate, traction
from ..problem import timefunctions as tf
from ..problem.conditions import displacement_fields
from .tables import NUM, check_keys, choice, fail, integer, number


def time_function(spec, where: str):
    """A number, or a table {kind = constant|ramp|step|staircase|table, ...}."""
    if isinstance(spec, NUM) and not isinstance(spec, bool):
        return tf.constant(number({"value": spec}, "value", where))
    kinds = {"constant": ({"value"}, set()), "ramp": ({"value", "duration"}, {"start"}),
             "step": ({"value"}, {"start"}), "staircase": ({"increment", "interval", "count"}, set()),
             "table": ({"times", "values"}, set())}
    if not isinstance(spec, dict) or spec.get("kind") not in kinds:
        fail(where, f"{spec!r} is out of range: allowed a number or a table with kind in "
              f"{sorted(kinds)}")
    req, opt = kinds[spec["kind"]]
    check_keys(spec, where, req | {"kind"}, opt)
    k = spec["kind"]
    if k == "constant":
        return tf.constant(number(spec, "value", where))
    if k == "ramp":
        return tf.ramp(number(spec, "value", where), number(spec, "duration", where, 0, strict_low=True),
                       number(spec, "start", where, 0, default=0.0))
    if k == "step":
        return tf.step(number(spec, "value", where), number(spec, "start", where, 0, default=0.0))
    if k == "staircase":
        return tf.staircase(number(spec, "increment", where),
                            number(spec, "interval", where, 0, strict_low=True),
                            integer(spec, "count", where))
    try:
        return tf.table(spec["times"], spec["values"])
    except (ValueError, TypeError) as err:
        fail(where, str(err))


def conditions(data, where, dim):
    """The ``[[dirichlet]]``, ``[[traction]]`` and ``[[flux]]`` tables as conditions."""
    fields = {*displacement_fields(dim), "c"}
    dirichlet, tractions, fluxes = [], [], []
    for k, d in enumerate(data.get("dirichlet", [])):
        w = f"{where}: dirichlet[{k}]"
        check_keys(d, w, {"field", "boundary", "value"}, set())
        dirichlet.append(Dirichlet(choice(d, "field", w, fields), str(d["boundary"]),
                                   time_function(d["value"], f"{w}.value")))
    for k, d in enumerate(data.get("traction", [])):
        w = f"{where}: traction[{k}]"
        if dim == 1:
            check_keys(d, w, {"boundary", "value"}, set())
            tractions.append(Traction(str(d["boundary"]), time_function(d["value"], f"{w}.value")))
        else:
            check_keys(d, w, {"boundary"}, {"tx", "ty"})
            tractions.append(traction(str(d["boundary"]), time_function(d.get("tx", 0.0), f"{w}.tx"),
                                      time_function(d.get("ty", 0.0), f"{w}.ty")))
    for k, d in enumerate(data.get("flux", [])):
        w = f"{where}: flux[{k}]"
        check_keys(d, w, {"boundary", "value"}, set())
        q = time_function(d["value"], f"{w}.value")
        fluxes.append(Flux(str(d["boundary"]), q))
    return tuple(dirichlet), tuple(tractions), tuple(fluxes)


def plates(data, where, dim) -> tuple:
    """The ``[[plate]]`` tables: ``boundary``, ``field`` (the plate's normal: "u" in 1D, "ux"
    or "uy" in 2D), ``force`` (the resultant, a number or a time function table) and
    ``frictionless`` (default true)."""
    out = []
    fields = set(displacement_fields(dim))
    for k, d in enumerate(data.get("plate", [])):
        w = f"{where}: plate[{k}]"
        check_keys(d, w, {"boundary", "field", "force"}, {"frictionless"})
        free = d.get("frictionless", True)
        if not isinstance(free, bool):
            fail(f"{w}.frictionless", f"{free!r} is out of range: allowed true or false")
        out.append(plate(str(d["boundary"]), choice(d, "field", w, fields),
                         time_function(d["force"], f"{w}.force"), free))
    return tuple(out)


def pressures(data, where, dim) -> tuple:
    """The ``[[pressure]]`` tables of a 2D scene: ``boundary`` and ``value`` (Pa, a number or
    a time function table), a normal pressure along the facets' outward normals."""
    out = []
    for k, d in enumerate(data.get("pressure", [])):
        w = f"{where}: pressure[{k}]"
        if dim != 2:
            fail(w, "a normal pressure is out of range on a 1D mesh: allowed a [[traction]]")
        check_keys(d, w, {"boundary", "value"}, set())
        out.append(Pressure(str(d["boundary"]), time_function(d["value"], f"{w}.value")))
    return tuple(out)


def membranes(data, where) -> tuple:
    """The ``[[membrane]]`` tables: ``boundary``, ``h`` (the skin's permeance, m/s, > 0) and
    ``c_bath`` (the bath's concentration increment, mol/m³, a number or a time function
    table; default 0): an outward flux h (c − c_bath) there."""
    out = []
    for k, d in enumerate(data.get("membrane", [])):
        w = f"{where}: membrane[{k}]"
        check_keys(d, w, {"boundary", "h"}, {"c_bath"})
        h = number(d, "h", w, 0, strict_low=True)
        out.append(Membrane(str(d["boundary"]), h, time_function(d.get("c_bath", 0.0), f"{w}.c_bath")))
    return tuple(out)
