"""Each output of a configuration's run, checked against a value obtained another way.

A run with a stationary end (every load but the flux) is held to the exact uniform state of
:mod:`hydrolab.verify.pairs.exact`: nodal u and c, and every output (probes, strain, stress,
flux, content, energy, the plate's displacement and force, the npz and XDMF files read back).
A flux run has no stationary state; there the content must fall at exactly q × area per unit
time once the flux is constant (each scheme conserves it step by step), and the other outputs
are recomputed independently from the nodal state: probes at nodes are the nodal values,
strains and fluxes are central differences of the interpolated fields inside a cell, the
stress is the 3D law on those strains, the energy a quadrature of ½ ε·Cε + ½ (RT/c0) X c²
(rung 2 in 2D: its Cauchy stress, pulled-back flux and content written out in
:mod:`hydrolab.verify.pairs.recompute`).

Each check returns the relative error (0 is exact); :data:`TOLERANCE` bounds it: the runs end
thirty diffusion times after the last load change (the slowest mode, measured to decay like
e^(-0.75 t/τ), is left below 1e-9 of the load) and after enough steps for θ = 1/2 to damp the
stiffest mode below 1e-12; what remains is round-off of the solves (condition ~1e8 at most)
or of the differences, and the worst case measured is 6e-8.
"""
from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from ...post import energy, interpolate, ion_content, ion_flux, reaction, strain, stress
from ...post.plates import plate_displacements, plate_forces
from ...problem import assemble_system
from . import exact
from .recompute import RECOMPUTED, recomputed
from .scene import probe_points
from .scenario import A, FINAL, T_LOAD, area

TOLERANCE = 1e-6


def _rel(got, want, scale) -> float:
    return float(np.max(np.abs(np.asarray(got, float) - np.asarray(want, float))) / scale)


def state_error(config: dict, problem, t: float, st) -> float:
    """Nodal u and c against the exact stationary state (scale: the largest exact value)."""
    ex = exact.stationary(config)
    u = exact.displacement(ex, problem.mesh.nodes)
    scale_u = max(np.abs(u).max(), 1e-30)
    scale_c = max(abs(ex.c), FINAL["c"])
    return max(_rel(st.u, u, scale_u), _rel(st.c, ex.c, scale_c))


def printed_error(config, problem, states) -> float:
    """The printed Eq. (38) diverges once anything excites it; a mechanical load present from
    the start leaves the body at its stationary state, where it may stay (nothing to amplify
    but round-off): either is what the printed signs give."""
    diverged = divergence_error(states)
    if config["time"] == "constant" and config["load"] not in ("c", "flux", "membrane"):
        return min(diverged, state_error(config, problem, *states[-1]))
    return diverged


def divergence_error(states) -> float:
    """0 when the run blows up as the printed Eq. (38) does (its −X and −K_c make diffusion
    run backwards): |c| grows at each of the last ten steps, and either ends past 100 × its
    largest value in the first ten (round-off, if that is all there is) or grows faster at
    each step than at the one before (exponential growth, however slow: a run settling to a
    stationary state grows more slowly at each step); or, growing in alternation, each of
    its even and odd steps' sequences grows so; else inf."""
    peaks = np.array([np.abs(s.c).max() for _, s in states])
    start = max(peaks[:10].max(), 1e-300)
    rises = np.diff(peaks[-12:])
    growing = np.all(rises[1:] > 0)
    if growing and (peaks[-1] > 1e2 * start or np.all(np.diff(rises) > 0)):
        return 0.0
    # a growth that alternates (the most unstable mode's factor negative): each of the two
    # interleaved sequences grows faster at each step than at the one before
    halves = (np.diff(peaks[-13::2]), np.diff(peaks[-12::2]))
    return 0.0 if all(np.all(r > 0) and np.all(np.diff(r) > 0) for r in halves) else np.inf


def flux_balance_error(problem, states) -> float:
    """|ΔN/Δt + q·area| / (q·area) over the last step (the flux constant since T_LOAD)."""
    (t0, s0), (t1, s1) = states[-2], states[-1]
    side = area(_geometry(problem))
    rate = (ion_content(problem, s1.u, s1.c) - ion_content(problem, s0.u, s0.c)) / (t1 - t0)
    assert t0 > T_LOAD
    return abs(rate + FINAL["flux"] * side) / (FINAL["flux"] * side)


def _geometry(problem) -> str:
    return "1d" if problem.mesh.dim == 1 else problem.plane


def output_error(config: dict, problem, states, raw=None) -> float:
    """The configuration's output against its exact or independent value; ``raw``: the run's
    own states when ``states`` ends in the mean of its last two (their round-off counts)."""
    t, st = states[-1]
    kind = config["output"]
    if (config["load"] == "flux" or config["scheme"] == "paper-printed") and kind in RECOMPUTED:
        return recomputed(kind, config, problem, st)
    if kind == "plate":
        return _plate(config, problem, t, st)
    if kind == "reaction":
        return _reaction(config, problem, t, st, (raw or states)[-2:])
    if kind in ("npz", "xdmf"):
        return _files(kind, problem, states)
    ex = exact.stationary(config)
    pts = probe_points("1d" if problem.mesh.dim == 1 else problem.plane)
    scale_s = max(np.abs(ex.stress[np.isfinite(ex.stress)]).max(), 1e3)
    if kind == "probes":
        u = interpolate(problem.mesh, problem.element, _nodal_u(problem, st), pts)
        want = exact.displacement(ex, pts)
        return max(_rel(u, want, np.abs(want).max() or 1e-30),
                   _rel(interpolate(problem.mesh, problem.element, st.c, pts), ex.c, FINAL["c"]))
    if kind == "strain":
        want = exact.voigt(ex, ex.strain)
        return _rel(strain(problem, st.u, pts), np.broadcast_to(want, (2, want.size)), np.abs(want).max())
    if kind == "stress":
        want = np.nan_to_num(exact.voigt(ex, ex.stress))
        return _rel(stress(problem, st.u, st.c, pts), np.broadcast_to(want, (2, want.size)), scale_s)
    if kind == "flux":
        return _rel(ion_flux(problem, st.c, pts, u=st.u), 0.0, problem.material.D * FINAL["c"] / A)
    if kind == "content":
        want = exact.content(ex, problem.model)
        return _rel(ion_content(problem, st.u, st.c), want, problem.material.c0 * ex.volume * 1e-3)
    if kind == "energy":
        want = exact.energy(ex)
        return _rel(energy(assemble_system(problem, config["capacity"]), st.u, st.c), want, want)
    raise AssertionError(f"output {kind!r} without a check")


def _nodal_u(problem, st) -> np.ndarray:
    return st.u.reshape(problem.mesh.n_nodes, -1) if problem.mesh.dim == 2 else st.u


def _plate(config, problem, t, st) -> float:
    """The plate's displacement (exact ε_2 A, or ε_1 A in 1D) and its force recovered from
    the state (the imposed resultant: S A per unit thickness, S π A² on a body of
    revolution, S per unit area in 1D); without a plate, none of either."""
    system = assemble_system(problem, config["capacity"])
    disp, force = plate_displacements(system, st.u), plate_forces(system, st.u, st.c, t)
    if config["load"] != "plate":
        return 0.0 if disp.size == force.size == 0 else np.inf
    ex, k = exact.stationary(config), 0 if problem.mesh.dim == 1 else 1
    side = area(_geometry(problem))
    if config["scheme"] == "paper-printed":       # it diverges, no stationary end: the plate's
        top = problem.mesh.boundaries[problem.plates[0].boundary]   # displacement is that of
        nodal = _nodal_u(problem, st).reshape(problem.mesh.n_nodes, -1)[top, k]   # its nodes
        return _rel(disp, nodal, max(np.abs(nodal).max(), 1e-30))
    return max(_rel(disp, ex.strain[k] * A, abs(ex.strain[k] * A)),
               _rel(force, FINAL["plate"] * side, FINAL["plate"] * side))


def _reaction(config, problem, t, st, last) -> float:
    """The supports' force along the load (the bottom rollers' in 2D, the left end's in 1D).
    At a stationary end: −P_load × area, P the exact state's nominal stress (force per
    reference area, the area the reference one: the Cauchy stress but at finite strain in
    2D).  Otherwise (a flux, or the printed scheme's diverging states) global equilibrium,
    which holds at every state: it
    balances the load's resultant (the top's support with it under a prescribed u; zero for
    a flux or a concentration load: the chemical stress is self-equilibrated), to the
    round-off of the internal forces it sums."""
    system = assemble_system(problem, config["capacity"])
    one, load = problem.mesh.dim == 1, config["load"]
    k = 0 if one else 1
    support = lambda side: reaction(system, st.u, st.c, side, t)[k]
    got = support("left" if one else "bottom")
    side = area(_geometry(problem))
    if load != "flux" and config["scheme"] != "paper-printed":
        ex = exact.stationary(config)
        want = -ex.nominal[k] * side                 # force per reference area × its area
        return abs(got - want) / max(abs(want), FINAL["traction"] * side)
    applied = {"traction": FINAL["traction"], "plate": FINAL["plate"],
               "pressure": -FINAL["pressure"]}.get(load, 0.0) * side
    if load == "u":
        got += support("right" if one else "top")
    terms = max((abs(system.K_s) @ np.abs(np.ravel(s.u))         # round-off: ε × this
                 + abs(system.coupling) * (abs(system.M) @ np.abs(s.c))).sum() for _, s in last)
    return abs(got + applied) / max(FINAL["traction"] * side, 1e-8 * terms)   # ε × cond ≤ 1e-8


def _files(kind: str, problem, states) -> float:
    """Written and read back (npz: np.load; XDMF: meshio's reader): bit for bit."""
    import meshio

    from ...io import Result, write_npz, write_xdmf
    mesh = problem.mesh
    times = np.array([t for t, _ in states])
    result = Result("pair", problem.element.name, times, mesh.nodes, mesh.cells,
                    np.array([s.u for _, s in states]), np.array([s.c for _, s in states]),
                    (), np.zeros((0, mesh.dim)), np.zeros((times.size, 0)),
                    np.zeros((times.size, 0)), 0.0)
    with tempfile.TemporaryDirectory() as folder:
        if kind == "npz":
            with np.load(write_npz(result, Path(folder) / "pair.npz")) as data:
                same = np.array_equal(data["u"], result.u) and np.array_equal(data["c"], result.c) \
                    and np.array_equal(data["times"], times)
            return 0.0 if same else np.inf
        path = write_xdmf(result, Path(folder) / "pair.xdmf")
        with meshio.xdmf.TimeSeriesReader(str(path)) as reader:
            reader.read_points_cells()
            t, data, _ = reader.read_data(reader.num_steps - 1)
        u = data["u"][:, :mesh.dim].reshape(result.u[-1].shape)
        same = t == times[-1] and np.array_equal(data["c"], result.c[-1]) and np.array_equal(u, result.u[-1])
        return 0.0 if same else np.inf


__all__ = ["TOLERANCE", "divergence_error", "flux_balance_error", "output_error",
           "printed_error", "state_error"]
