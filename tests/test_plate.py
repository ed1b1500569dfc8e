"""The 2D plate: the rollers plate is the 1D model, symmetry, conservation, well-posedness,
reactions."""
import dataclasses

import numpy as np
import pytest

from hydrolab.fem.elements import CELLS, get

from hydrolab import Material
from hydrolab.verify import analytic
from hydrolab.problem import Dirichlet, step
from hydrolab.mesh import rectangle
from hydrolab.problem import Problem, assemble_system, rollers, traction
from hydrolab.post import fit_rate
from hydrolab.post import ion_content, l2_error, reaction
from hydrolab.problem import layer
from hydrolab.solve import integrate

L = 1e-3
MAT = Material()
SCALE = L**2 / MAT.effective_diffusivity()
EPS = np.finfo(float).eps


def rollers_column(element, n, material=MAT, c_b=10.0, start=0.0):
    mesh = rectangle(0.3 * L, L, 1, n, element)
    return Problem(mesh, get(element), material, initial_c=start,
                        dirichlet=rollers("left", "right", "bottom") + (Dirichlet("c", "top", c_b),))


@pytest.mark.parametrize("convention", ["swelling", "printed"])
@pytest.mark.parametrize("element, line", [("q4", "line2"), ("q9", "line3")])
def test_rollers_plate_is_the_1d_model(element, line, convention):
    m = Material(convention=convention)
    plate = rollers_column(element, 8, m)
    column = layer(m, L, 8, line, c_b=10.0)
    times = np.linspace(0, 0.2 * SCALE, 21)
    y = plate.mesh.nodes[:, 1]
    order = np.argsort(column.mesh.nodes[:, 0])
    for (t, s2), (_, s1) in zip(integrate(plate, times), integrate(column, times)):
        at_y = lambda v: np.interp(y, column.mesh.nodes[order, 0], v[order])
        assert np.max(np.abs(s2.c - at_y(s1.c))) <= 1e3 * EPS * 10.0
        assert np.max(np.abs(s2.u[:, 1] - at_y(s1.u))) <= 1e4 * EPS * np.abs(s1.u).max() + 1e-30
        assert np.max(np.abs(s2.u[:, 0])) <= 1e4 * EPS * np.abs(s1.u).max() + 1e-30


def test_rollers_plate_converges_to_the_exact_series():
    t1, t2 = 0.02 * SCALE, 0.1 * SCALE
    exact = lambda t, k: (lambda p: analytic.concentration_load(p[:, 1], [t], MAT, L, 10.0)[k][:, 0])
    errs = []
    for n in (4, 8, 16):
        p = rollers_column("q4", n, start=lambda xy: exact(t1, 0)(xy))
        *_, (t, s) = integrate(p, np.linspace(t1, t2, 401), "bdf2")
        errs.append(l2_error(p, s.c, exact(t, 0)) / l2_error(p, 0 * s.c, exact(t, 0)))
    assert abs(fit_rate([L / n for n in (4, 8, 16)], errs) - 2.0) <= 0.15


def symmetric_plate(element):
    mesh = rectangle(2 * L, L, 6, 3, element)
    centre = np.flatnonzero(np.isclose(mesh.nodes[:, 0], L) & np.isclose(mesh.nodes[:, 1], 0))
    mesh = dataclasses.replace(mesh, boundaries={**mesh.boundaries, "centre": centre})
    bcs = (Dirichlet("uy", "bottom", 0.0), Dirichlet("ux", "centre", 0.0),
           Dirichlet("c", "left", 10.0), Dirichlet("c", "right", 10.0))
    return Problem(mesh, get(element), MAT, dirichlet=bcs,
                        tractions=(traction("top", 0.0, step(-2e3)),))


@pytest.mark.parametrize("element", ["q4", "q9"])     # diagonal-cut triangles are not mirror images
def test_symmetric_scene_gives_symmetric_fields(element):
    p = symmetric_plate(element)
    xy = p.mesh.nodes
    mirror = np.lexsort(((np.round(xy[:, 0] / L, 9)), np.round(xy[:, 1] / L, 9)))
    mirrored = np.lexsort((np.round((2 * L - xy[:, 0]) / L, 9), np.round(xy[:, 1] / L, 9)))
    pair = np.empty(xy.shape[0], int)
    pair[mirror] = mirrored
    assert np.allclose(xy[pair, 0], 2 * L - xy[:, 0]) and np.allclose(xy[pair, 1], xy[:, 1])
    for t, s in integrate(p, np.linspace(0, 0.1 * SCALE, 11)):
        assert np.max(np.abs(s.c - s.c[pair])) <= 1e3 * EPS * 10.0
        assert np.max(np.abs(s.u[:, 0] + s.u[pair, 0])) <= 1e4 * EPS * np.abs(s.u).max()
        assert np.max(np.abs(s.u[:, 1] - s.u[pair, 1])) <= 1e4 * EPS * np.abs(s.u).max()


CLOSED = [("q4", "strain", "consistent"), ("q4", "strain", "lumped"), ("t6", "strain", "consistent"),
          ("t3", "strain", "lumped"), ("q9", "stress", "consistent"), ("q9", "stress", "lumped")]


@pytest.mark.parametrize("scheme", ["backward-euler", "crank-nicolson", "bdf2"])
@pytest.mark.parametrize("element, plane, capacity", CLOSED)
def test_closed_plate_conserves_its_ions_over_1000_steps(element, plane, scheme, capacity):
    mesh = rectangle(2 * L, L, 6, 3, element)
    blob = lambda xy: 20.0 * np.exp(-((xy[:, 0] - 0.5 * L)**2 + (xy[:, 1] - 0.7 * L)**2) / (0.2 * L)**2)
    p = Problem(mesh, get(element), MAT, dirichlet=rollers("left", "bottom"),
                     initial_c=blob, plane=plane)
    content = np.array([ion_content(p, s.u, s.c) for _, s in
                        integrate(p, np.linspace(0, SCALE, 1001), scheme, capacity=capacity)])
    assert content.size == 1001
    assert np.max(np.abs(content - content[0])) <= 1e-12 * abs(content[0])


def free_plate(material, plane="strain", element="q4"):
    """A plate free in its plane (symmetry rollers on two sides only)."""
    return Problem(rectangle(2 * L, L, 4, 2, element), get(element), material, plane=plane,
                   dirichlet=rollers("left", "bottom") + (Dirichlet("c", "top", 1.0),))


def discrete_storage(p):
    from hydrolab.problem.wellposed import discrete_storage as s_h
    return s_h(p.blocks, p.fixed_displacement_dofs(), p.material.RTc0, p.case.factors(p.material)[2])


def test_printed_convention_is_judged_on_the_scenes_own_constraints():
    """With λ+μ < RT c0 < λ+2μ the laterally confined column (1D, and the rollers column in
    2D) is well posed and the free plate is not: the guard reads the discrete storage of the
    scene itself, not a modulus chosen by dimension."""
    m0 = Material(convention="printed")
    c0 = (m0.plane_strain_bulk + 0.5 * (m0.oedometric - m0.plane_strain_bulk)) / m0.RT
    m = Material(convention="printed", c0=c0)
    layer(m, L, 4, c_b=1.0)
    rollers_column("q4", 4, m)
    with pytest.raises(ValueError, match=r"ill-posed.*s_h = -.*plane-strain, λ\+μ"):
        free_plate(m)
    m = Material(convention="printed", c0=1.01 * m0.bulk / m0.RT)
    with pytest.raises(ValueError, match="ill-posed.*plane-stress"):
        free_plate(m, "stress")
    with pytest.raises(ValueError, match="^plane"):
        Problem(rectangle(L, L, 2, 2), get("q4"), MAT, plane="shell")


@pytest.mark.parametrize("element", ["q4", "t6"])
def test_discrete_storage_lies_between_the_uniform_mode_and_the_free_bound(element):
    """Cε:ε ≥ (λ+μ)(tr ε)² for every plane strain (a body free of constraints: bulk modulus K
    in plane stress), so s_h ≥ 1 − RT c0/(λ+μ) (resp. K) whatever the constraints; a uniform
    c is an exact discrete mode of the free plate (uniform swelling), which attains that
    bound, and of the rollers column (uniaxial strain, λ+2μ), whose s_h it bounds from above.
    One column of Q4 cells on rollers carries no lateral motion at all: s_h equals the
    uniaxial value; T6's interior nodes let the column bulge at its free top, below it."""
    m = Material(convention="printed", c0=50.0)
    rt_c0 = m.RTc0
    lam, mu = m.E * m.nu / ((1 + m.nu) * (1 - 2 * m.nu)), m.E / (2 * (1 + m.nu))
    free, confined, bulk = 1 - rt_c0 / (lam + mu), 1 - rt_c0 / (lam + 2 * mu), 1 - rt_c0 / (lam + 2 * mu / 3)
    assert discrete_storage(free_plate(m, "strain", element)) == pytest.approx(free, abs=1e-12)
    assert discrete_storage(free_plate(m, "stress", element)) == pytest.approx(bulk, abs=1e-12)
    column = discrete_storage(rollers_column(element, 4, m))
    if element == "q4":
        assert column == pytest.approx(confined, abs=1e-12)
    else:
        assert free - 1e-12 <= column < confined - 1e-3


@pytest.mark.parametrize("element", CELLS[2])
def test_reaction_balances_the_applied_traction(element):
    mesh = rectangle(0.5 * L, L, 2, 4, element)
    p = Problem(mesh, get(element), MAT, dirichlet=rollers("left", "bottom"),
                     tractions=(traction("top", 1e3, -1e4),))
    system = assemble_system(p)
    *_, (t, s) = integrate(p, [0.0, 100.0, 200.0])
    r_bottom = reaction(system, s.u, s.c, "bottom", t)
    r_left = reaction(system, s.u, s.c, "left", t)
    width = 0.5 * L
    # the bottom rollers carry the vertical load, the left rollers the horizontal one
    assert r_bottom[1] == pytest.approx(1e4 * width, rel=1e-9)
    assert r_left[0] == pytest.approx(-1e3 * width, rel=1e-9)


def test_initial_concentration_per_region_and_lumping_guard():
    from hydrolab.mesh import with_region
    mesh = with_region(rectangle(2 * L, L, 4, 2), "ends", lambda c: np.abs(c[:, 0] - L) > 0.5 * L)
    p = Problem(mesh, get("q4"), MAT, dirichlet=rollers("left", "bottom"),
                     initial_c={"ends": 441.0})
    c = p.initial_concentration()
    x = mesh.nodes[:, 0]
    assert np.all(c[(x < 0.5 * L) | (x > 1.5 * L)] == 441.0) and np.all(c[np.abs(x - L) < 0.4 * L] == 0)
    assert np.allclose(c[np.isclose(x, 0.5 * L) | np.isclose(x, 1.5 * L)], 220.5)   # border: mean
    # on a uniform mesh the interpolated field carries the piecewise-constant field's ions
    assert ion_content(p, 0 * mesh.nodes, c) == pytest.approx(441.0 * L * L, rel=1e-13)
    with pytest.raises(ValueError, match="initial_c: region"):
        Problem(mesh, get("q4"), MAT, dirichlet=rollers("left", "bottom"),
                     initial_c={"middle": 1.0}).initial_concentration()
    t6 = Problem(rectangle(L, L, 2, 2, "t6"), get("t6"), MAT, dirichlet=rollers("left", "bottom"))
    with pytest.raises(ValueError, match="^capacity = 'lumped' is out of range for element t6"):
        assemble_system(t6, "lumped")


@pytest.mark.parametrize("bcs, rank", [((), 0), ((Dirichlet("c", "top", 1.0),), 0),
                                       (rollers("left"), 2), (rollers("left", "right"), 2)])
def test_rigid_motions_left_free_are_refused(bcs, rank):
    with pytest.raises(ValueError, match=f"^dirichlet: the displacement conditions fix {rank} of"):
        Problem(rectangle(2 * L, L, 4, 2), get("q4"), MAT, dirichlet=bcs)


def ions_and_volume(p, u, c):
    """∫c dA and c0 ∫ε_v dA (per unit thickness) from the fields, with the 3D volume strain
    ε_v = tr ε + ε_zz; in plane stress σ_zz = 0 gives ε_zz = −(λ tr ε + χRT c)/(λ+2μ), written
    here from E and ν (not taken from hydrolab.model)."""
    from hydrolab.fem import geometry as pm, kernels as pk
    m = p.material
    lam, mu = m.E * m.nu / ((1 + m.nu) * (1 - 2 * m.nu)), m.E / (2 * (1 + m.nu))
    cells = p.mesh.cells
    geo = pm.geometry(p.element, p.mesh.nodes[cells])
    c_q = c[cells] @ geo.N.T                                     # (n_el, nq)
    tr = np.einsum("eai,eqai->eq", u[cells], geo.G)
    if p.plane == "stress":
        ezz = -(lam * tr + m.chi * m.RT * c_q) / (lam + 2 * mu)
        return np.sum(geo.wdet * c_q) + m.c0 * np.sum(geo.wdet * ezz), m.c0 * np.sum(geo.wdet * tr)
    return np.sum(geo.wdet * c_q), m.c0 * np.sum(geo.wdet * tr)


LOADED = [("q4", "strain", "backward-euler", "consistent"), ("t3", "strain", "bdf2", "lumped"),
          ("q9", "stress", "crank-nicolson", "consistent"), ("q4", "stress", "bdf2", "lumped"),
          ("t6", "stress", "bdf2", "consistent")]


@pytest.mark.filterwarnings("ignore::hydrolab.solve.bounds.MonotonicityWarning")
@pytest.mark.parametrize("convention", ["swelling", "printed"])
@pytest.mark.parametrize("element, plane, scheme, capacity", LOADED)
def test_loaded_closed_plate_exchanges_ions_and_volume_but_conserves_their_sum(
        element, plane, scheme, capacity, convention):
    """Closed to ions, on rollers, pressed then pulled on its top: the mean stress is not
    zero, so ions and volume strain exchange; the sum of the two must not change."""
    from hydrolab.problem import table
    m = Material(convention=convention)
    t_end = 0.5 * SCALE
    load = table([0.0, 0.3 * t_end, t_end], [0.0, -2e4, 5e3])
    p = Problem(rectangle(2 * L, L, 6, 3, element), get(element), m,
                     dirichlet=rollers("left", "bottom"), tractions=(traction("top", 3e3, load),),
                     initial_c=lambda xy: 5.0 * (xy[:, 0] < L), plane=plane)
    times = np.concatenate([[0.0], np.geomspace(1e-3 * t_end, t_end, 50)])
    states = [s for _, s in integrate(p, times, scheme, capacity=capacity)]
    parts = np.array([ions_and_volume(p, s.u, s.c) for s in states])
    total = parts.sum(axis=1)
    assert np.ptp(parts[:, 0]) > 0.1 * abs(total[0]) and np.ptp(parts[:, 1]) > 0.1 * abs(total[0])
    # round-off: ~eps (1 + Δt D/h²) a step over 50 steps with Δt D/h² ≲ 30
    assert np.max(np.abs(total - total[0])) <= 1e-11 * abs(total[0])
    # post2d.ion_content measures the same quantity
    assert ion_content(p, states[-1].u, states[-1].c) == pytest.approx(total[-1], rel=1e-12)


@pytest.mark.parametrize("plane", ["strain", "stress"])
@pytest.mark.parametrize("convention", ["swelling", "printed"])
def test_total_stress_carries_the_load_and_the_chemical_term(convention, plane):
    """Rollers column under a top traction, with c = c_b everywhere after three huge steps:
    equilibrium makes σ_yy the applied traction at every point, and the lateral rollers
    give ε_xx = 0, so σ_xx = λ' ε_yy + χRTβ c_b with ε_yy = (t̄ − χRTβ c_b)/(λ'+2μ)
    (λ', β: λ, 1 in plane strain; 2λμ/(λ+2μ), 2μ/(λ+2μ) in plane stress; here from E, ν)."""
    from hydrolab.post import stress
    m = Material(convention=convention)
    lam, mu = m.E * m.nu / ((1 + m.nu) * (1 - 2 * m.nu)), m.E / (2 * (1 + m.nu))
    lam_p, beta = (lam, 1.0) if plane == "strain" else (2 * lam * mu / (lam + 2 * mu), 2 * mu / (lam + 2 * mu))
    c_b, t_top = 10.0, -3e3
    p = Problem(rectangle(0.3 * L, L, 2, 4, "q9"), get("q9"), m, plane=plane,
                     dirichlet=rollers("left", "right", "bottom") + (Dirichlet("c", "top", c_b),),
                     tractions=(traction("top", 0.0, t_top),))
    # each step of 1e3 L²/D_eff leaves 1/(1 + π²/4·1e3) ≈ 4e-4 of the slowest mode: 6e-11 after
    # three; the step matrix's conditioning (~Δt D/h² ≈ 2e4) costs ~1e4 ulps of round-off
    *_, (_, s) = integrate(p, [0.0, 1e3 * SCALE, 2e3 * SCALE, 3e3 * SCALE], "backward-euler")
    points = np.array([[0.1 * L, 0.2 * L], [0.25 * L, 0.9 * L], [0.15 * L, 0.5 * L]])
    sig = stress(p, s.u, s.c, points)
    eyy = (t_top - m.chi * m.RT * beta * c_b) / (lam_p + 2 * mu)
    scale = m.RT * c_b
    assert np.max(np.abs(sig[:, 1] - t_top)) <= 1e-9 * scale
    assert np.max(np.abs(sig[:, 0] - (lam_p * eyy + m.chi * m.RT * beta * c_b))) <= 1e-9 * scale
    assert np.max(np.abs(sig[:, 2])) <= 1e-9 * scale
