"""The time-step bound below which a consistent capacity breaks the discrete maximum principle.

The conservation rows of a θ step read (S X + θΔt K_c) c_{n+1} = …, with S the storage of
the reduced equation (S = 1 − χRTc0/(λ+2μ): the short-wavelength, laterally constrained
response).  Overshoot and negative concentrations are excluded when this matrix is an
M-matrix, i.e. every off-diagonal S X_ij + θΔt K_ij ≤ 0.  Where X_ij > 0 and K_ij < 0 that
needs Δt ≥ S X_ij / (θ (−K_ij)); for linear elements in 1D, X_ij = h/6 and K_ij = −D/h give
Δt ≥ S h² / (6 θ D) (Thomée, *Galerkin FEM for Parabolic Problems*, §15; Fujii 1973).  In 1D
the exact bound, with u eliminated, is :func:`line2_bound`: a lumped X removes the h/6 but
the coupling keeps a positive off-diagonal for "swelling", so lumping needs Δt ≥ a h²/(4θD).
The overshoot needs a layer thinner than a cell, which only a sudden load makes (a jump of
a prescribed concentration, a traction or a flux, or a concentration applied at t = 0 that
differs from the initial field), so the warning looks at the steps taken within one bound
of each sudden load only.  The 2D warning uses the S estimate for a consistent X only (a
limitation: no warning for a lumped X but on linear cells in 1D).  The model line is of linear cells: for quadratic
cells, and for cells whose bound is infinite (pairs with X_ij > 0 and K_ij ≥ 0: T3's right
triangles, Q4 cells longer one way than the other; no Δt makes them monotone), the warning
quotes the element's measured overshoot against the bound of linear cells of its cell size.
"""
from __future__ import annotations

import warnings

import numpy as np
import scipy.sparse as sp

from ..fem.geometry import facet_geometry
from ..problem.forms import facet_loads
from ..problem.timefunctions import TimeFunction, as_time_function, evaluate
from .pattern import same_pattern


class MonotonicityWarning(UserWarning):
    """Δt, h and the capacity violate the derived monotonicity bound."""


def storage(material) -> float:
    """S = 1 − χ RT c0 / (λ + 2μ)."""
    return 1.0 + material.swelling_strain


def line2_bound(material, h: float, theta: float = 1.0, capacity: str = "consistent") -> float:
    """The exact bound for linear elements in 1D, with u eliminated.

    Equilibrium makes the strain of each element ε_e = −χRT c̄_e/(λ+2μ) (c̄_e its mean c),
    so c0 Mᵀu adds a (h/4) to both the diagonal and the off-diagonal of each element's
    capacity, a = −χRTc0/(λ+2μ).  The off-diagonal h/6 + a h/4 − θΔt D/h ≤ 0 needs
    Δt ≥ (h²/(θ D)) (1/6 + a/4); a lumped X removes the h/6 but not the coupling's a h/4, so
    "swelling" (a > 0) still needs Δt ≥ (h²/(θ D)) a/4.
    """
    a = material.swelling_strain
    x_part = 1 / 6 if capacity == "consistent" else 0.0
    return max(0.0, h**2 / (theta * material.D) * (x_part + a / 4))


def monotone_step_bound(X: sp.spmatrix, K_c: sp.spmatrix, s: float, theta: float = 1.0) -> float:
    """Smallest Δt (s) for which S X + θΔt K_c has no positive off-diagonal entry (inf if none;
    0 if X is diagonal)."""
    x = sp.coo_matrix(X)
    off = x.row != x.col
    rows, cols, xv = x.row[off], x.col[off], x.data[off]
    pos = xv > 0
    if not pos.any():
        return 0.0
    if _one_pattern(X, K_c):          # two blocks of one sparsity plan: K_c's data in X's order
        k = K_c.data[off][pos]
    else:
        k = np.asarray(K_c.tocsr()[rows[pos], cols[pos]]).ravel()
    if np.any(k >= 0):
        return float("inf")
    return float(np.max(s * xv[pos] / (theta * (-k))))


def _one_pattern(X: sp.spmatrix, K_c: sp.spmatrix) -> bool:
    """Whether X and K_c are CSR matrices storing the same entries in the same order."""
    return (sp.isspmatrix_csr(X) and sp.isspmatrix_csr(K_c)
            and same_pattern(K_c, X.indptr, X.indices))


def jumps(value, initial: np.ndarray | None = None, points: np.ndarray | None = None,
          t0: float = 0.0) -> list:
    """Times (s) at which a load's value changes suddenly: each jump of a stepped time
    function; for a :class:`Field` or a plain function of t (whose jumps cannot be listed),
    t0 when its value at t0+ (the next float) differs from that at t0 (by more than 1e-9 of
    either, at ``points``); and t0 when a prescribed concentration differs there from the
    ``initial`` nodal values at its ``points`` (a load applied at once).  Ramps and tables
    are continuous."""
    out = []
    if isinstance(value, TimeFunction):
        if value.kind == "steps":
            v = np.asarray(value.values)
            out += [float(t) for t, a, b in zip(value.times, v[:-1], v[1:]) if a != b]
    elif points is not None and _differ(evaluate(value, points, t0),
                                        evaluate(value, points, np.nextafter(t0, np.inf)), 1e-9):
        out.append(float(t0))
    if initial is not None and initial.size and _differ(evaluate(value, points, t0), initial, 1e-12):
        out.append(float(t0))
    return sorted(set(out))


def _differ(a: np.ndarray, b: np.ndarray, rel: float) -> bool:
    scale = max(np.abs(a).max(initial=0.0), np.abs(b).max(initial=0.0), 1e-300)
    return bool(np.abs(np.asarray(a) - np.asarray(b)).max(initial=0.0) > rel * scale)


def sudden_loads(problem, t0: float = 0.0) -> list[tuple[float, str, bool]]:
    """(time, which load, whether it is mechanical) of every sudden change of a load, of
    every kind: a prescribed concentration (also against the initial state at t = 0), a
    traction, a pressure, a plate's force, a prescribed displacement, a flux, a membrane's
    bath (its steps; at t = 0 the skin's flux is finite, no jump of c).  A mechanical
    jump changes c at once through the coupling (the undrained response), and a boundary
    held at its concentration then meets it in a thin layer; the adaptive stepper restarts
    at each (its error estimate cannot bridge one), and a mechanical one at the first time
    starts a run with the undrained response.  ``t0``: the first time, where loads given as
    fields or functions of t are compared with their value just after it (and prescribed
    concentrations with the initial state)."""
    mesh, c_init = problem.mesh, problem.initial_concentration()
    facet = problem.element.facet        # facet loads are compared where they are integrated
    on = lambda b: facet_geometry(facet, mesh.nodes[mesh.facets[b]])[2].reshape(-1, mesh.dim)
    out = []
    for k, d in enumerate(problem.dirichlet):
        ids = mesh.boundaries[d.boundary]
        initial = c_init[ids] if d.field == "c" else None
        out += [(t, f"dirichlet[{k}] ({d.field} on {d.boundary!r})", d.field != "c")
                for t in jumps(d.value, initial, mesh.nodes[ids], t0)]
    for load in facet_loads(problem):          # tractions (per component), pressures, fluxes, baths
        out += [(t, f"{load.label} (on {load.boundary!r})", load.field == "u")
                for t in jumps(as_time_function(load.value), None, on(load.boundary), t0)]
    for k, plate in enumerate(problem.plates):
        out += [(t, f"plate[{k}] (on {plate.boundary!r})", True)
                for t in jumps(as_time_function(plate.force), None, on(plate.boundary), t0)]
    f, inside = problem.body_force, mesh.nodes[mesh.cells].mean(axis=1)   # cell centres
    if f is not None and _differ(np.asarray(f.fn(inside, t0), dtype=float),     # (n, dim)
                                 np.asarray(f.fn(inside, np.nextafter(t0, np.inf)), dtype=float), 1e-9):
        out.append((float(t0), "the body force", True))
    return sorted(out)


def steps_after(times: np.ndarray, start: float, window: float) -> np.ndarray:
    """Sizes (s) of the steps of ``times`` that begin in [start, start + window]: those taken
    while the layer a sudden load at ``start`` makes is still thinner than a cell."""
    begin, size = times[:-1], np.diff(times)
    return size[(begin >= start) & (begin <= start + window)]


#: the predicted overshoot, as a fraction of the jump a sudden load makes, below which no
#: warning is given (the conventions page states it): 1 % of a load is what a plot starts to show
THRESHOLD = 0.01
#: cells of the model line of :func:`model_overshoot` (the layer a bound's steps reach is
#: about one cell thick: 64 cells hold it with the far end at rest to round-off)
MODEL_CELLS = 64
#: the 2D estimate's margin: on Example 1's plate (Q4, c held on three sides, one to three
#: backward-Euler steps of 0.001 to 0.9 bounds) the measured overshoot was up to 3.7 times
#: the 1D model's (a corner meets two fronts); so the model is multiplied by 4 (measured,
#: held by ``tests/test_stability.py``)
MARGIN_2D = 4.0


def model_overshoot(steps, off: float, diag: float, theta: float) -> float:
    """The largest overshoot or undershoot, as a fraction of the jump, of a uniform line of
    linear cells (h = 1, D = 1) after its end node's c jumps by 1, over θ steps of the
    dimensionless sizes ``steps`` (Δt D/h²): max over steps and nodes of max(c − 1, −c).
    ``off`` and ``diag``: the capacity's off-diagonal and interior diagonal per h (for the
    layer with u eliminated cell by cell, 1/6 + a/4 and 2/3 + a/2 consistent, a/4 and 1 + a/2
    lumped; see :func:`line2_bound`).  The first step of backward Euler gives
    max(−c) = (Δt D/h²) r²/o exactly, r the root of o r² + d r + o = 0 in (−1, 0)."""
    from scipy.linalg import solve_banded
    n = MODEL_CELLS
    c = np.zeros(n + 1)
    c[0] = 1.0
    worst = 0.0
    tri = lambda o, d: (np.full(n - 1, o), np.full(n - 1, d))
    for k in np.asarray(steps, dtype=float):
        (o_l, d_l), (o_r, d_r) = tri(off - theta * k, diag + 2 * theta * k), \
            tri(off + (1 - theta) * k, diag - 2 * (1 - theta) * k)
        rhs = d_r * c[1:-1] + o_r * (c[:-2] + c[2:])
        rhs[0] -= o_l[0] * 1.0                     # the end node, held at 1
        band = np.vstack([np.r_[0.0, o_l[1:]], d_l, np.r_[o_l[:-1], 0.0]])
        c[1:-1] = solve_banded((1, 1), band, rhs)
        worst = max(worst, float(np.max(c[1:-1] - 1.0)), float(np.max(-c[1:-1])))
    return max(worst, 0.0)


def predicted_overshoot(problem, steps, bound: float, theta: float, capacity: str) -> float:
    """The overshoot (fraction of the jump) :func:`model_overshoot` predicts for the step
    sizes ``steps`` (s) taken within one bound of a sudden load.  In 1D for linear elements
    it is exact (the largest cell; the tests compare it with the runs to 5 digits).  In 2D it
    is an estimate: the model line of a consistent capacity with the laterally constrained
    coupling a = S − 1, its steps scaled to the same bound, times :data:`MARGIN_2D`."""
    m = problem.material
    a = m.swelling_strain
    if problem.mesh.dim == 1 and problem.element.order == 1:
        h = np.diff(np.sort(problem.mesh.nodes[:, 0])).max()
        off, diag = (1 / 6 + a / 4, 2 / 3 + a / 2) if capacity == "consistent" else (a / 4, 1 + a / 2)
        return model_overshoot(np.asarray(steps) * m.D / h**2, off, diag, theta)
    off, diag = 1 / 6 + a / 4, 2 / 3 + a / 2
    k = np.asarray(steps) / bound * off / theta          # θk = off where Δt = bound
    return MARGIN_2D * model_overshoot(k, off, diag, theta)


def warn_if_not_monotone(system, times, theta: float, capacity: str) -> None:
    """Warn (:class:`MonotonicityWarning`, once per run) when the steps taken just after a
    sudden load (:func:`sudden_loads`, within one bound of it: :func:`steps_after`) are
    below the bound *and* the overshoot they let through exceeds :data:`THRESHOLD` of the
    jump; the message says how large.  Where the model line of linear cells describes the
    element (linear cells with a finite bound: :func:`line2_bound` in 1D, exact;
    :func:`monotone_step_bound` with the laterally constrained storage S for a consistent
    capacity in 2D, an estimate) the overshoot is predicted for the run's own steps
    (:func:`predicted_overshoot`); elsewhere (quadratic cells, and cells whose bound is
    infinite) the bound is :func:`reference_bound`'s and the size the element's measured
    figure (:attr:`~hydrolab.fem.elements.Element.overshoot`), which was measured after
    jumps of a prescribed c; after a mechanical jump the undrained start's own spike beside a
    drained face (the scenes page, *When a load starts*) is the largest c, and on the gallery's scenes
    the steps below the bound that follow added nothing to it (``tests/test_stability.py``),
    so such a jump is not warned about there.  Runs without a sudden load
    (smooth data, manufactured solutions) are not warned about: the overshoot the bound
    excludes needs a layer thinner than a cell."""
    if theta == 0:
        return
    problem = system.problem
    el = problem.element
    if problem.mesh.dim == 1 and el.order == 1:
        x = problem.mesh.nodes[:, 0]
        bound = line2_bound(problem.material, np.diff(np.sort(x)).max(), theta, capacity)
    elif capacity != "consistent":
        return
    elif el.order > 1:                    # the model line does not describe them: no own bound
        bound = np.inf
    else:
        bound = monotone_step_bound(system.X, system.K_c, storage(problem.material), theta)
    measured = bool(np.isinf(bound))      # quadratic cells, or linear ones no step makes monotone
    if measured:
        bound = reference_bound(problem, theta)
    if not np.isfinite(bound) or bound == 0:
        return
    times = np.asarray(times, dtype=float)
    for when, load, mechanical in _layer_loads(problem, float(times[0])):
        if measured and mechanical:       # measured after jumps of c only (see the docstring)
            continue
        steps = steps_after(times, when, bound)
        if not (steps < bound).any():
            continue
        size = el.overshoot if measured else predicted_overshoot(problem, steps, bound, theta, capacity)
        if size > THRESHOLD:
            _warn(steps.min(), bound, when, load, capacity, problem.mesh.dim, size,
                  el if measured else None)
            return


def _layer_loads(problem, t0: float) -> list:
    """(time, name, mechanical) of the sudden loads that make a boundary layer of c: all but
    a mechanical load on a closed body (its undrained response is uniform: no boundary held at c)."""
    drained = (any(d.field == "c" for d in problem.dirichlet)      # a face held at c, or a skin
               or any(load.name == "bath" for load in facet_loads(problem)))
    return [(when, load, mechanical) for when, load, mechanical in sudden_loads(problem, t0)
            if drained or not mechanical]


#: on a body of revolution the overshoot outlasts the bound of plane cells of the same size:
#: measured on Example 1's section turned about its left side (Q4, Q8, Q9, T3, T6, c held on
#: the outer face and the top), 1.8-3.3 % at 3 plane bounds, 0-1.6 % at 4, none at 5; so
#: its reference bound is 5 plane bounds (``tests/test_stability.py`` holds the message's
#: promise, below 1 % at twice it)
AXISYMMETRIC_FACTOR = 5.0


def reference_bound(problem, theta: float) -> float:
    """The bound (s) of linear cells of the mesh's cell size h (the largest extent of a cell
    along an axis), against which an element's measured overshoot is quoted: in 1D
    :func:`line2_bound` for a consistent capacity; in 2D that of square Q4 cells,
    S h²/(3 θ D), where the edge neighbours' S X_ij = S h²/18 meets θΔt K_ij = −θΔt D/6
    (Example 1's plate, h = 1 mm: 923 s, as :func:`monotone_step_bound`), times
    :data:`AXISYMMETRIC_FACTOR` on a body of revolution."""
    mesh, m = problem.mesh, problem.material
    h = float(np.ptp(mesh.nodes[mesh.cells], axis=1).max())
    if mesh.dim == 1:
        return line2_bound(m, h, theta)
    plane = storage(m) * h**2 / (3 * theta * m.D)
    return plane * (AXISYMMETRIC_FACTOR if problem.case.axisymmetric else 1.0)


def _warn(dt: float, bound: float, when: float, load: str, capacity: str, dim: int,
          size: float, measured=None) -> None:
    """Warn of the overshoot ``size``: predicted, or for ``measured`` (an element the model
    line does not describe, ``bound`` then :func:`reference_bound`) its measured figure."""
    remedy = ("use capacity='lumped' or steps of at least the bound"
              if capacity == "consistent" else "use steps of at least the bound")
    caveat = ("" if dim == 1 else
              " (in 2D the bound and the size are estimates, and the coupled solution itself "
              "can leave the range of its loads: compare with a finer run in space and time)")
    if measured is None:
        warnings.warn(f"dt = {dt:.4g} s is below {bound:.4g} s, the step under which a "
                      f"{capacity} capacity lets c overshoot or go negative near sudden loads "
                      f"(here {load} at t = {when:.4g} s): predicted {100 * size:.2g} % of the "
                      f"jump; {remedy}{caveat}", MonotonicityWarning, stacklevel=4)
        return
    name = measured.name
    why = ("its cells are not described by the model line of linear cells" if measured.order > 1
           else "no step size makes its matrix monotone on these cells")
    warnings.warn(f"dt = {dt:.4g} s is below {bound:.4g} s (the bound of linear cells of this "
                  f"size) near a sudden load (here {load} at t = {when:.4g} s): a consistent "
                  f"capacity on {name} cells lets c overshoot or go negative by an amount "
                  f"hydrolab does not predict for them ({why}); measured: up to "
                  f"{100 * size:.2g} % of the jump, and below 1 % with steps of at least twice "
                  "the bound; use such steps, or compare with a finer run in space and time",
                  MonotonicityWarning, stacklevel=4)
