"""An atlas of hard cases: each function measures the failure of a naive choice and the
effect of its remedy, and returns the numbers (tests assert them; ``11_stability`` shows them).
"""
from __future__ import annotations

import warnings

import numpy as np
import scipy.sparse as sp

from ..fem.elements import get as get_element
from ..mesh import line, rectangle
from ..model import Material
from ..post import energy, fit_rate, ion_content, l2_error, l2_norm
from ..problem import (Dirichlet, Field, Piecewise, Problem, Traction, assemble_system, layer,
                       rollers)
from ..solve import MonotonicityWarning, initial_state, integrate
from ..solve.bounds import line2_bound
from ..problem import wellposed
from ..solve.stepping import Operators
from . import analytic
from ..errors import InputError

M = Material()
L, CB = 1e-3, 10.0


def _quiet(run):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MonotonicityWarning)
        return list(run)


def step_load_extremes(scheme: str, n_steps: int, dt_ratio: float, capacity="consistent",
                       startup: int = 0, n_el: int = 20, element: str = "line2") -> dict:
    """Concentration load on the layer; Δt = dt_ratio · h²/D.  Overshoot max(c)/c_b − 1 and
    undershoot −min(c)/c_b over all steps, and the oscillation at the node next to x = L:
    the mean |ratio| of successive deviations from the exact solution (≈ 1: no decay)."""
    p = layer(M, L, n_el, element, c_b=CB)
    h = L / n_el
    dt = dt_ratio * h**2 / M.D
    times = dt * np.arange(n_steps + 1)
    states = _quiet(integrate(p, times, scheme, capacity=capacity, startup=startup))
    c = np.array([s.c for _, s in states[1:]])
    x = p.mesh.nodes[:, 0]
    near = int(np.argsort(np.abs(x - (L - h)))[0])
    exact, _ = analytic.concentration_load(x[near:near + 1], times[1:], M, L, CB)
    dev = c[:, near] - exact[0]
    ratios = np.abs(dev[1:] / np.where(dev[:-1] == 0, np.inf, dev[:-1]))
    sign_changes = int(np.sum(np.sign(dev[1:]) != np.sign(dev[:-1])))
    return {"overshoot": max(c.max() / CB - 1, 0.0), "undershoot": max(-c.min() / CB, 0.0),
            "decay_per_step": float(np.median(ratios[: max(3, n_steps // 2)])),
            "sign_changes": sign_changes, "dt": dt}


def first_negative_step(n_el: int = 20, lo: float = 1e-4, hi: float = 10.0) -> dict:
    """Bisect (in log Δt) the largest BE step whose first step from rest under the load gives a
    negative c, against the derived bound (:func:`hydrolab.solve.bounds.line2_bound`)."""
    p = layer(M, L, n_el, "line2", c_b=CB)
    h = L / n_el
    # negative beyond round-off (far nodes hold values ~1e-300 computed with errors ~1e-17 c_b)
    negative = lambda dt: _quiet(integrate(p, [0.0, dt], "backward-euler"))[1][1].c.min() < -1e-9 * CB
    lo_dt, hi_dt = lo * h**2 / M.D, hi * h**2 / M.D
    assert negative(lo_dt) and not negative(hi_dt)
    for _ in range(60):
        mid = np.sqrt(lo_dt * hi_dt)
        lo_dt, hi_dt = (mid, hi_dt) if negative(mid) else (lo_dt, mid)
    return {"measured": hi_dt, "derived": line2_bound(M, h), "h2_over_D": h**2 / M.D}


def lumping_cost(n_el: int = 20, n_steps: int = 100) -> dict:
    """Accuracy of lumped against consistent capacity at τ = 0.05 (same steps)."""
    out = {}
    for cap in ("consistent", "lumped"):
        p = layer(M, L, n_el, "line2", c_b=CB)
        t_end = 0.05 * L**2 / M.effective_diffusivity()
        *_, (t, s) = _quiet(integrate(p, np.linspace(0, t_end, n_steps + 1), "backward-euler",
                                      capacity=cap))
        ex = lambda x: analytic.concentration_load(np.ravel(x), [t], M, L, CB)[0].reshape(np.shape(x))
        out[cap] = l2_error(p, s.c, ex) / l2_norm(p, ex)
    return out


def printed_near_bound(fractions=(0.5, 0.9, 0.99, 0.999), n_el: int = 8) -> dict:
    """"printed" with RT c0 = f·(λ+2μ): the discrete storage (:func:`discrete_storage`) → 0,
    condition number of the scaled step matrix, and the refusal beyond the bound."""
    rows = []
    for f in fractions:
        m = Material(convention="printed", c0=f * M.oedometric / M.RT)
        p = layer(m, L, n_el, c_b=1.0)
        rows.append({"fraction": f, "storage": discrete_storage(p),
                     "cond": _step_cond(assemble_system(p), 1.0)})
    try:
        layer(Material(convention="printed", c0=1.01 * M.oedometric / M.RT), L, n_el, c_b=1.0)
        refused = ""
    except InputError as err:
        refused = str(err)
    return {"rows": rows, "refused": refused}


def discrete_storage(problem) -> float:
    """The problem's discrete storage s_h (:func:`hydrolab.problem.wellposed.discrete_storage`:
    u eliminated, the smallest eigenvalue against the mass matrix) for the "printed"
    convention.  A uniform c is an eigenvector (its strain is uniform), with eigenvalue
    S = 1 − RTc0/(λ+2μ) in the 1D layer."""
    _, _, capacity = problem.case.factors(problem.material)
    return wellposed.discrete_storage(problem.blocks, problem.fixed_displacement_dofs(),
                                      problem.material.RTc0, capacity)


def _step_cond(system, dt):
    """Condition number of the row-scaled, Jacobi-scaled backward-Euler step matrix (free
    dofs), dense."""
    ops = Operators(system)
    a = sp.vstack([ops.equilibrium, ops.capacity + dt * ops.diffusion])
    a = (sp.diags(ops.rows()) @ a).toarray()
    free = np.setdiff1d(np.arange(a.shape[0]), system.fixed())
    a = a[np.ix_(free, free)]
    d = 1 / np.sqrt(np.abs(np.diag(a)))
    return float(np.linalg.cond(d[:, None] * a * d))


def unguarded_blow_up(n_el: int = 4, n_steps: int = 30) -> dict:
    """Beyond the bound, on a tiny case with the guard bypassed: the unstable growth per step."""
    m = Material(convention="printed", c0=1.2 * M.oedometric / M.RT)
    el = get_element("line2")
    p = object.__new__(Problem)        # skip __post_init__ (the refusal) on purpose
    for k, v in dict(mesh=line(L, n_el, 1), element=el, material=m,
                     dirichlet=(Dirichlet("u", "left", 0.0), Dirichlet("c", "right", 1.0)),
                     tractions=(Traction("right", 0.0),), fluxes=(), initial_c=0.0, plane=None,
                     body_force=None, source=None, integration="full").items():
        object.__setattr__(p, k, v)
    dt = 0.01 * (L / n_el) ** 2 / M.D
    try:
        c = [np.abs(s.c).max() for _, s in _quiet(integrate(p, dt * np.arange(n_steps + 1)))]
        return {"max_c": c, "growth": float(c[-1] / c[-2]), "error": ""}
    except FloatingPointError as err:
        return {"max_c": [], "growth": float("inf"), "error": str(err)}


def _stream_problem(element, n, nu, integration="full"):
    """Divergence-free u = U curl(ψ), ψ = sin²(πx) sin²(πy) on the unit square (× L), c ≡ 0:
    f = −μ Δu whatever λ, so the exact solution does not depend on ν."""
    m = Material(nu=nu)
    k = np.pi / L
    U = 1e-6

    def u_exact(p):
        x, y = p[:, 0], p[:, 1]
        sx, cx, sy, cy = np.sin(k * x), np.cos(k * x), np.sin(k * y), np.cos(k * y)
        return U * np.column_stack([2 * k * sx**2 * sy * cy, -2 * k * sx * cx * sy**2]) * L

    def force(p, t):
        x, y = p[:, 0], p[:, 1]
        sx, cx, sy, cy = np.sin(k * x), np.cos(k * x), np.sin(k * y), np.cos(k * y)
        # Δ of u (done by hand from the product rule, checked in the tests by finite differences)
        c2x, c2y, s2x, s2y = np.cos(2 * k * x), np.cos(2 * k * y), np.sin(2 * k * x), np.sin(2 * k * y)
        lap_ux = U * L * k**3 * (2 * c2x * s2y - 4 * sx**2 * s2y)
        lap_uy = -U * L * k**3 * (2 * c2y * s2x - 4 * sy**2 * s2x)
        return -m.mu * np.column_stack([lap_ux, lap_uy])
    mesh = rectangle(L, L, n, n, element)
    bcs = tuple(Dirichlet(f, s, 0.0) for s in ("left", "right", "bottom", "top") for f in ("ux", "uy", "c"))
    p = Problem(mesh, get_element(element), m, dirichlet=bcs, body_force=Field(force),
                integration=integration)
    return p, u_exact


def locking(nus=(0.3, 0.49, 0.499, 0.4999), n: int = 8) -> dict:
    """Relative L2 error of u against ν for Q4 (full), Q4 (selective), Q9 (full)."""
    out = {}
    for label, el, integ in (("q4", "q4", "full"), ("q4 selective", "q4", "selective"), ("q9", "q9", "full")):
        errs = []
        for nu in nus:
            p, ue = _stream_problem(el, n, nu, integ)
            u = initial_state(assemble_system(p)).u
            errs.append(l2_error(p, u, ue) / l2_error(p, 0 * u, ue))
        out[label] = errs
    return {"nu": list(nus), "errors": out}


def aspect_ratio(thickness_ratios=(1.0, 10.0, 100.0, 1000.0), n_y: int = 4) -> dict:
    """A plate lx = ratio · ly in uniaxial strain (rollers): error against the 1D series and the
    condition number of the scaled step matrix, with cells of aspect ratio lx/nx : ly/ny."""
    rows = []
    for r in thickness_ratios:
        ly = L
        mesh = rectangle(r * ly, ly, 4, n_y, "q9")
        p = Problem(mesh, get_element("q9"), M, dirichlet=rollers("left", "right", "bottom")
                         + (Dirichlet("c", "top", CB),))
        t_end = 0.05 * ly**2 / M.effective_diffusivity()
        *_, (t, s) = _quiet(integrate(p, np.linspace(0, t_end, 101), "bdf2"))
        ex = lambda q: analytic.concentration_load(q[:, 1], [t], M, ly, CB)[0][:, 0]
        rows.append({"aspect": r * n_y / 4, "error": l2_error(p, s.c, ex) / l2_error(p, 0 * s.c, ex),
                     "cond": _step_cond(assemble_system(p), t_end / 100) if mesh.n_nodes < 400 else float("nan")})
    return {"rows": rows}


def graded(ratios=(1.0, 10.0, 100.0), n: int = 16) -> dict:
    """The 1D-like column on a mesh graded towards the loaded top: error and conditioning."""
    rows = []
    for g in ratios:
        mesh = rectangle(0.2 * L, L, 1, n, "q4", grading={"top": g} if g > 1 else None)
        p = Problem(mesh, get_element("q4"), M, dirichlet=rollers("left", "right", "bottom")
                         + (Dirichlet("c", "top", CB),))
        t_end = 0.01 * L**2 / M.effective_diffusivity()
        *_, (t, s) = _quiet(integrate(p, np.linspace(0, t_end, 201), "bdf2"))
        ex = lambda q: analytic.concentration_load(q[:, 1], [t], M, L, CB)[0][:, 0]
        rows.append({"grading": g, "error": l2_error(p, s.c, ex) / l2_error(p, 0 * s.c, ex),
                     "cond": _step_cond(assemble_system(p), t_end / 200)})
    return {"rows": rows}


def discontinuous_initial(capacity: str, n_el: int = 40, n_steps: int = 40, dt_ratio: float = 0.1) -> dict:
    """Example 4 in 1D: c = 441 on the first 5 % of a closed layer, 0 elsewhere; extremes of c
    over the run against the initial bounds [0, 441]."""
    el = get_element("line2")
    p = Problem(line(L, n_el, 1), el, M, dirichlet=(Dirichlet("u", "left", 0.0),),
                tractions=(Traction("right", 0.0),),
                initial_c=Piecewise(breaks=(0.05 * L + 1e-12,), values=(441.0, 0.0)))
    dt = dt_ratio * (L / n_el) ** 2 / M.D
    c = np.array([s.c for _, s in _quiet(integrate(p, dt * np.arange(n_steps + 1), "backward-euler",
                                                   capacity=capacity))])
    return {"min": float(c.min()), "max": float(c.max())}


def steady_in_one_step(element: str = "line3", n_el: int = 8) -> dict:
    """One backward-Euler step of 1e6 L²/D from rest reaches the steady state c = c_b and
    u = −χRT c_b x/(λ+2μ); error relative to it."""
    p = layer(M, L, n_el, element, c_b=CB)
    t, s = _quiet(integrate(p, [0.0, 1e6 * L**2 / M.D], "backward-euler"))[-1]
    x = p.mesh.nodes[:, 0]
    u_ss = -M.chi * M.RT * CB * x / M.oedometric
    return {"c_error": float(np.abs(s.c - CB).max() / CB), "u_error": float(np.abs(s.u - u_ss).max() / np.abs(u_ss).max())}


def long_run(n_steps: int = 10_000, scheme: str = "crank-nicolson") -> dict:
    """A closed layer over n_steps: ion-content drift and the energy's largest rise."""
    el = get_element("line2")
    p = Problem(line(L, 20, 1), el, M, dirichlet=(Dirichlet("u", "left", 0.0),),
                tractions=(Traction("right", 0.0),),
                initial_c=Piecewise(breaks=(0.5 * L,), values=(0.0, 20.0)))
    system = assemble_system(p)
    times = np.linspace(0, 5 * L**2 / M.D, n_steps + 1)
    q, e = [], []
    for _, s in _quiet(integrate(p, times, scheme)):
        q.append(ion_content(p, s.u, s.c))
        e.append(energy(system, s.u, s.c))
    q, e = np.array(q), np.array(e)
    return {"drift": float(np.abs(q - q[0]).max() / abs(q[0])), "energy_rise": float(np.max(np.diff(e)) / e[0]),
            "energy_ratio": float(e[-1] / e[0])}


def stability_map(ratios=(0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0), n_steps: int = 30) -> dict:
    """Overshoot + undershoot (fraction of c_b) against Δt D/h² for schemes and capacities."""
    curves = {}
    for scheme, cap, startup in (("backward-euler", "consistent", 0), ("backward-euler", "lumped", 0),
                                 ("crank-nicolson", "consistent", 0), ("crank-nicolson", "lumped", 0),
                                 ("crank-nicolson", "consistent", 2), ("bdf2", "consistent", 0),
                                 ("bdf2", "lumped", 0)):
        label = f"{scheme}{' +2 BE' if startup else ''}, {cap}"
        curves[label] = [(lambda r: r["overshoot"] + r["undershoot"])(
            step_load_extremes(scheme, n_steps, q, cap, startup)) for q in ratios]
    return {"ratios": list(ratios), "curves": curves}


SUDDEN_SCHEMES = ("crank-nicolson", "bdf2", "tr-bdf2", "backward-euler")


def sudden_load_orders(n_steps=(10, 20, 40, 80), schemes=SUDDEN_SCHEMES, n_el: int = 64) -> dict:
    """Relative L2 error of c at τ = 0.1 after a concentration load applied at t = 0 (the
    layer on 64 line3 cells, whose spatial error is far below these), for each scheme and
    number of equal steps, and the fitted order over the last three.  The jump excites every
    mode: an L-stable scheme (BDF2, TR-BDF2) damps the fast ones at once; Crank–Nicolson
    carries them (amplification → −1), and its error at coarse steps is that of the jump
    (about 400 times TR-BDF2's at 10 steps), its order seen only once the steps resolve it."""
    p = layer(M, L, n_el, "line3", c_b=CB)
    t_end = 0.1 * L**2 / M.effective_diffusivity()
    out = {"n_steps": list(n_steps), "errors": {}, "rates": {}}
    for scheme in schemes:
        errs = []
        for n in n_steps:
            *_, (t, s) = _quiet(integrate(p, np.linspace(0.0, t_end, n + 1), scheme))
            ex = lambda x: analytic.concentration_load(np.ravel(x), [t], M, L, CB)[0].reshape(np.shape(x))
            errs.append(l2_error(p, s.c, ex) / l2_norm(p, ex))
        out["errors"][scheme] = errs
        out["rates"][scheme] = fit_rate([1.0 / n for n in n_steps[1:]], errs[1:])
    return out
