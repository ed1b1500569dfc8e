"""Terzaghi's consolidation, in 1D (a layer of line elements) and in 2D (a column of rollers):
the history of c at the impermeable base and of the settlement of the loaded top, against
the classical series of :func:`hydrolab.verify.analytic.traction_load` (Terzaghi 1923;
Carslaw & Jaeger §3.3), which holds in both conventions."""
from __future__ import annotations

import numpy as np

from .. import analytic
from .measure import histories, relative_max, scene
from ...errors import InputError

TRACTION = -1e4            # Pa, the sudden compressive total traction of the scenes
#: errors are measured from τ = D_eff t / L² = 0.01 on: before it the drained layer at the top
#: is thinner than a cell and every mesh misses it by O(h) (the scenes start at t = 0+)
TAU_FROM = 0.01
CASES = ("terzaghi_1d", "terzaghi_2d")


def exact(sc, t: np.ndarray) -> dict:
    """The series at the base and the top of the scene's layer: ``c:base`` (nt,) mol/m³ and
    ``u:top`` (nt,) m, for times t (nt,) s (t = 0 read as 0+, the undrained state)."""
    m, length = sc.problem.material, _length(sc)
    c, u = analytic.traction_load([0.0, length], np.maximum(t, 1e-300), m, length, TRACTION)
    return {"c:base": c[0], "u:top": u[1]}


def _length(sc) -> float:
    return float(np.ptp(sc.problem.mesh.nodes[:, -1]))


def errors(case: str, resolution: int, n_steps: int, convention: str = "swelling",
           element: str | None = None) -> dict:
    """Largest errors over the scene's output times from τ = :data:`TAU_FROM` on, of the base
    concentration (relative to the undrained c_i) and of the top settlement (relative to the
    final one), on ``resolution`` cells along the layer and ``n_steps`` time steps; ``c_0``
    is the computed base concentration at 0+ (the undrained response)."""
    if case not in CASES:
        raise InputError(f"case = {case!r} is out of range: allowed one of {CASES}")
    key = "n_el" if case == "terzaghi_1d" else "ny"
    geometry = {key: resolution} | ({"element": element} if element else {})
    sc = scene(case, geometry, {"n_steps": n_steps}, convention)
    return measured(sc, histories(sc))


def measured(sc, run: dict) -> dict:
    """The errors of a run (:func:`~hydrolab.verify.gallery.measure.histories`) of a
    Terzaghi scene: ``c``, ``u``, ``c_0`` and ``c_i`` as in :func:`errors`."""
    ref = exact(sc, run["t"])
    m = sc.problem.material
    c_i = analytic.undrained_concentration(m, TRACTION)
    keep = run["t"] >= TAU_FROM * _length(sc)**2 / m.effective_diffusivity()
    return {"c": relative_max(run["c:base"], ref["c:base"], c_i, keep),
            "u": relative_max(run["u:top"], ref["u:top"], ref["u:top"][-1], keep),
            "c_0": float(run["c:base"][0]), "c_i": c_i}


__all__ = ["CASES", "errors", "exact", "measured"]
