"""Mandel's problem (structured and distorted meshes), Cryer's sphere and the cylinder
between rigid plates: the centre concentration history, its overshoot and the plate
settlement, against the series of :mod:`hydrolab.verify.poroelastic`, through the Biot map
p = s RT c (s = −χ: +1 "swelling", −1 "printed").

Errors are the largest over the scene's output times from τ = c t/a² = :data:`TAU_FROM` on
(before it the drained layer at the boundary is thinner than a cell and every mesh misses it
by O(h)): the centre c relative to the undrained c(0+), the settlement relative to its
drained value."""
from __future__ import annotations

import numpy as np

from ..poroelastic import Biot, Cryer, Cylinder, Mandel, overshoot, pressure_sign
from .measure import histories, peak, relative_max, scene
from ...errors import InputError

CASES = ("mandel", "mandel_distorted", "cryer", "cylinder")
TAU_FROM = 0.01


def series(sc):
    """The exact solution of a gallery scene, built from the scene's own geometry and load."""
    p = sc.problem
    biot = Biot.from_material(p.material)
    lx, ly = np.ptp(p.mesh.nodes, axis=0)
    if p.pressures:                                            # Cryer: a pressure on the sphere
        return Cryer(biot, lx, p.pressures[0].value(1.0))
    force = -p.plates[0].force(1.0)                            # compressive, on the top plate
    if p.case.axisymmetric:
        return Cylinder(biot, lx, ly, force)
    return Mandel(biot, lx, ly, force)


def exact(sc, t: np.ndarray) -> dict:
    """``c:centre`` (nt,) mol/m³ and, with a plate, ``plate`` (nt,) m at the times t (s)."""
    case, m = series(sc), sc.problem.material
    out = {"c:centre": case.pressure(np.zeros(1), t)[0] * pressure_sign(m) / m.RT}
    if sc.problem.plates:
        out["plate"] = case.settlement(t)
    return out


def errors(case: str, geometry: dict | None = None, n_steps: int | None = None,
           convention: str = "swelling") -> dict:
    """The run of gallery ``case`` with ``geometry`` entries replaced and ``n_steps`` steps,
    against its series: ``c`` and ``plate`` (relative errors, see the module docstring),
    ``c_0`` (the computed c at 0+) and ``c_0_exact``, ``peak`` and ``peak_exact`` (value in
    mol/m³ and time in s of the centre c's maximum), ``ratio`` (peak / c(0+) of the series)."""
    if case not in CASES:
        raise InputError(f"case = {case!r} is out of range: allowed one of {CASES}")
    sc = scene(case, geometry, {} if n_steps is None else {"n_steps": n_steps}, convention)
    run = histories(sc)
    out = measured(sc, run)
    c0 = out["c_0_exact"]
    out["peak"] = peak(run["t"], run["c:centre"])
    top = overshoot(series(sc))
    out["peak_exact"] = (top.ratio * c0, top.time)
    out["ratio"] = top.ratio
    return out


def measured(sc, run: dict) -> dict:
    """The errors of a run (:func:`~hydrolab.verify.gallery.measure.histories`) of gallery
    scene ``sc``: ``c`` and, with a plate, ``plate`` (module docstring); ``c_0`` and
    ``c_0_exact``, the centre c at 0+."""
    ref, s = exact(sc, run["t"]), series(sc)
    keep = s.tau(run["t"]) >= TAU_FROM
    c0 = ref["c:centre"][0]
    out = {"c": relative_max(run["c:centre"], ref["c:centre"], c0, keep),
           "c_0": float(run["c:centre"][0]), "c_0_exact": float(c0)}
    if "plate" in ref:
        out["plate"] = relative_max(run["plate"], ref["plate"], s.drained()["settlement"], keep)
    return out


__all__ = ["CASES", "TAU_FROM", "errors", "exact", "measured", "series"]
