"""The rigid plate (one normal displacement for a face, a given resultant) and the undrained
start of a sudden load: exact drained and undrained states, symmetry of the condensed step
matrix, the resultant recovered from the state, conservation, and the refusals."""
import numpy as np
import pytest

from hydrolab.fem.elements import CELLS, get
import scipy.sparse as sp

from hydrolab import Material
from hydrolab.fem.ties import tie_matrix
from hydrolab.mesh import rectangle
from hydrolab.post import ion_content
from hydrolab.post.plates import plate_displacements, plate_forces
from hydrolab.problem import Dirichlet, Problem, assemble_system, rollers, step, traction
from hydrolab.problem.conditions import plate
from hydrolab.solve import integrate
from hydrolab.solve.stepping import Operators

A, B = 1e-3, 0.5e-3            # half width and half height of a Mandel specimen, m
FORCE = -100.0                 # N per m of thickness on the half plate: σ_yy = −1e5 Pa
EPS = np.finfo(float).eps


def specimen(element="q4", convention="swelling", force=FORCE, drained=True, n=(6, 3), **kw):
    """The quarter of a Mandel specimen: rollers on the symmetry lines, the plate on top,
    the right face free and (if ``drained``) at the bath's concentration."""
    m = Material(convention=convention)
    conditions = rollers("left", "bottom") + ((Dirichlet("c", "right", 0.0),) if drained else ())
    return Problem(rectangle(A, B, *n, element), get(element), m, dirichlet=conditions,
                   plates=(plate("top", "uy", force),), **kw)


def undrained_constants(m: Material):
    """K_u, ν_u, Skempton's B of the Biot map (α = 1, M = χ-signed RT c0)."""
    k_u = m.bulk - m.chi * m.RTc0
    nu_u = (3 * k_u - 2 * m.mu) / (2 * (3 * k_u + m.mu))
    return k_u, nu_u, -m.chi * m.RTc0 / k_u


@pytest.mark.parametrize("element", CELLS[2])
def test_drained_plate_is_uniaxial_stress_in_plane_strain(element):
    """A constant force is present from the start: the drained state, σ_yy = F/a uniform,
    σ_xx = 0, so ε_yy = (1 − ν²) σ_yy / E: exact on every element (a linear field)."""
    p = specimen(element)
    (_, s), = list(integrate(p, [0.0, 1.0]))[:1]
    m, sy = p.material, FORCE / A
    w = plate_displacements(assemble_system(p), s.u)
    assert w[0] == pytest.approx((1 - m.nu**2) * sy / m.E * B, rel=1e3 * EPS)
    top = p.mesh.boundaries["top"]
    assert np.ptp(s.u[top, 1]) <= 1e3 * EPS * abs(w[0])


@pytest.mark.parametrize("convention", ["swelling", "printed"])
def test_sudden_force_starts_undrained(convention):
    """A closed specimen under a sudden force: at 0+ the content is kept, so the state is the
    undrained elastic one: c = −χ p / RT with p = −B (1 + ν_u) σ_yy / 3, and
    ε_yy = (1 − ν_u²) σ_yy / E_u, E_u = 2μ(1 + ν_u) (exact to round-off on Q4)."""
    p = specimen(convention=convention, force=step(FORCE), drained=False)
    m, sy = p.material, FORCE / A
    _, nu_u, skempton = undrained_constants(m)
    (t0, s0), (_, s1) = list(integrate(p, [0.0, 10.0]))
    pressure = -skempton * (1 + nu_u) * sy / 3
    assert np.allclose(s0.c, -m.chi * pressure / m.RT, rtol=1e-10, atol=0)
    w = plate_displacements(assemble_system(p), s0.u)[0]
    assert w == pytest.approx((1 - nu_u**2) * sy / (2 * m.mu * (1 + nu_u)) * B, rel=1e-10)
    assert np.allclose(s1.c, s0.c, rtol=1e-10)               # closed: nothing moves after


def test_smeared_jump_keeps_the_first_step_drained_start():
    """jump="smeared": the state yielded at t0 is the rest state before the load."""
    p = specimen(force=step(FORCE), drained=False)
    (_, s0), _ = list(integrate(p, [0.0, 10.0], jump="smeared"))
    assert np.abs(s0.c).max() == 0 and np.abs(s0.u).max() == 0


def test_plate_force_is_recovered_from_the_state_at_every_step():
    """Σ over the plate's nodes of the internal forces equals the prescribed resultant while
    the pressure diffuses out (a wrong tie or a force on every node would break it)."""
    p = specimen(force=step(FORCE), n=(8, 2))
    sys = assemble_system(p)
    for t, s in integrate(p, [0.0, *np.geomspace(1.0, 1e5, 8)]):
        t = max(t, np.nextafter(0.0, 1.0))          # the state at 0 is the one just after the load
        assert plate_forces(sys, s.u, s.c, t)[0] == pytest.approx(FORCE, rel=1e-9)


def test_the_supports_carry_the_plate_force_at_every_step():
    """Recovered away from the plate: the reaction of the bottom rollers (the residual of (31)
    on dofs the tie does not touch, summed) balances the plate's force while the pressure
    diffuses out, to round-off.  The chemical term's share of the reaction is large here (c
    is of the order of the load's undrained response), so a reaction with that term's sign
    wrong, or a plate pushing with another force, fails."""
    from hydrolab.post.conserved import reaction
    p = specimen(force=step(FORCE), n=(8, 2))
    sys = assemble_system(p)
    shares = []
    for t, s in integrate(p, [0.0, *np.geomspace(1.0, 1e5, 8)]):
        t = max(t, np.nextafter(0.0, 1.0))
        r = reaction(sys, s.u, s.c, "bottom", t)
        assert r[1] == pytest.approx(-FORCE, rel=1e-9)
        chem = sys.coupling * (sys.M @ s.c)
        shares.append(abs(chem[2 * p.mesh.boundaries["bottom"] + 1].sum()) / abs(FORCE))
    assert max(shares) > 0.1                       # the check sees the chemical term


def test_condensed_step_matrix_is_symmetric():
    """Tᵀ (rows·A)_ff T is symmetric: the plate keeps the scheme's symmetric factorisation."""
    p = specimen(n=(4, 2))
    ops = Operators(assemble_system(p))
    a = sp.diags(ops.rows()) @ sp.vstack([ops.equilibrium, ops.capacity + 10.0 * ops.diffusion])
    lin = ops.linear
    red = lin.reduce(a.tocsc()[:, lin.free].tocsr()[lin.free], both=True).toarray()
    assert lin.tie is not None and red.shape[0] == lin.free.size - (p.mesh.boundaries["top"].size - 1)
    assert np.abs(red - red.T).max() <= 1e3 * EPS * np.abs(red).max()


def test_tie_matrix_maps_each_group_onto_its_first_dof():
    t = tie_matrix(np.array([0, 2, 3, 5, 7]), [np.array([7, 3])]).toarray()
    assert t.shape == (5, 4)
    assert t[2].tolist() == [0, 0, 1, 0] and t[4].tolist() == [0, 0, 1, 0]  # dofs 3 and 7 share
    assert t[3].tolist() == [0, 0, 0, 1]                                      # dof 5 alone
    with pytest.raises(ValueError, match="prescribed"):
        tie_matrix(np.array([0, 2]), [np.array([1, 2])])


def test_closed_specimen_under_a_plate_keeps_its_content():
    """No flux anywhere: the ion content ∫(c + c0 ε_v) is kept through the jump and after."""
    p = specimen(force=step(FORCE), drained=False, initial_c=5.0)
    contents = [ion_content(p, s.u, s.c) for _, s in integrate(p, [0.0, 1.0, 1e3])]
    assert np.ptp(contents) <= 1e3 * EPS * abs(contents[0])


def test_bonded_plate_holds_the_tangential_displacement():
    p = specimen(force=step(FORCE))
    bonded = Problem(p.mesh, p.element, p.material, dirichlet=p.dirichlet,
                     plates=(plate("top", "uy", step(FORCE), frictionless=False),))
    s = list(integrate(bonded, [0.0, 10.0]))[-1][1]
    assert np.abs(s.u[p.mesh.boundaries["top"], 0]).max() == 0.0
    free = list(integrate(p, [0.0, 10.0]))[-1][1]
    assert np.abs(free.u[p.mesh.boundaries["top"], 0]).max() > 0


@pytest.mark.parametrize("kwargs, match", [
    (dict(plates=(plate("top", "uy"),), dirichlet=(Dirichlet("uy", "top", 0.0),)), "both set"),
    (dict(plates=(plate("nowhere", "uy"),)), "boundary = 'nowhere'"),
    (dict(plates=(plate("top", "u"),)), "field = 'u' is out of range"),
    (dict(plates=(plate("top", "uy"),), tractions=(traction("top", ty=-5.0),)), "same face"),
    (dict(plates=(plate("top", "uy"), plate("top", "uy"))), "shares nodes"),
    (dict(plates=(plate("right", "ux"), plate("top", "uy", frictionless=False))),
     r"plates\[1\] \(uy on 'top'\) shares nodes with plates\[0\] \(ux on 'right'\)"),
])
def test_plate_refusals_name_the_parties(kwargs, match):
    mesh = rectangle(A, B, 2, 2, "q4")
    base = dict(dirichlet=rollers("left", "bottom"))
    base.update(kwargs)
    if "dirichlet" in kwargs:
        base["dirichlet"] = rollers("left", "bottom") + kwargs["dirichlet"]
    with pytest.raises(ValueError, match=match):
        Problem(mesh, get("q4"), Material(), **base)


def test_plate_field_and_force_refusals():
    with pytest.raises(ValueError, match="plate field = 'uz'"):
        plate("top", "uz")
    with pytest.raises(ValueError, match="jump = 'late'"):
        list(integrate(specimen(), [0.0, 1.0], jump="late"))


def test_plate_force_given_as_a_plain_function_of_t_is_the_same_load():
    """Data that depend on time only can be a plain function of t: a ramp written as a lambda
    gives the ramp time function's states exactly."""
    from hydrolab.problem import ramp
    as_ramp = specimen(force=ramp(FORCE, 50.0))
    as_function = specimen(force=lambda t: FORCE * min(t / 50.0, 1.0))
    times = [0.0, 10.0, 50.0, 200.0]
    for (_, a), (_, b) in zip(integrate(as_ramp, times), integrate(as_function, times)):
        assert np.array_equal(a.u, b.u) and np.array_equal(a.c, b.c)


def test_a_scene_with_a_plate_reports_its_displacement_and_force(tmp_path):
    """`hydrolab run` of the Mandel scene: the results hold the plate's displacement (the
    shared u_y of the top) and the resultant recovered from each state (the prescribed
    −10 N/m from 0+ on), also in the npz file."""
    from hydrolab.io import Scene
    from hydrolab.io.results import write_npz
    from hydrolab.io.runner import run
    from hydrolab.verify.gallery.measure import SCENES
    data = Scene.from_toml(SCENES / "gallery_mandel.toml").data
    data["time"] = dict(data["time"], n_steps=6)
    r = run(Scene(data, "mandel_short"))
    assert r.plate_names == ("top",) and r.plate_u.shape == (7, 1)
    top = r.u[:, np.asarray(Scene(data).problem.mesh.boundaries["top"]), 1]
    assert np.allclose(r.plate_u[:, 0], top.mean(axis=1), rtol=1e-12) and np.ptp(top, axis=1).max() < 1e-18
    assert np.allclose(r.plate_force[:, 0], -10.0, rtol=1e-9)
    saved = np.load(write_npz(r, tmp_path / "m.npz"))
    assert saved["plate_names"].tolist() == ["top"] and np.array_equal(saved["plate_force"], r.plate_force)


@pytest.mark.parametrize("change, match", [
    (lambda d: d["plate"][0].update(field="uz"), "plate\\[0\\].field"),
    (lambda d: d["plate"][0].update(frictionless="yes"), "frictionless"),
    (lambda d: d["time"].update(jump="late"), "jump"),
    (lambda d: d["geometry"].update(distort=0.5), "distort"),
    (lambda d: d["material"].update(plane="axisymmetric") or d["dirichlet"].pop(0), "axis"),
])
def test_scene_refusals_for_plates_jumps_and_meshes(change, match):
    from hydrolab.io import Scene
    from hydrolab.verify.gallery.measure import SCENES
    data = Scene.from_toml(SCENES / "gallery_mandel.toml").data
    change(data)
    with pytest.raises(ValueError, match=match):
        Scene(data, "bad")


def test_a_plate_keeps_one_factorisation_per_step_size():
    """Uniform steps: the undrained start's matrix and the step matrix, two factorisations
    for the whole run, with a plate as without."""
    from hydrolab.solve.integrate import initial_state, undrained_jump
    from hydrolab.solve.stepping import make_scheme
    method = make_scheme("backward-euler")
    plated = specimen(force=step(FORCE))
    pressed = Problem(plated.mesh, plated.element, plated.material, dirichlet=plated.dirichlet,
                      tractions=(traction("top", ty=step(FORCE / A)),))
    for p in (plated, pressed):
        sys_ = assemble_system(p)
        ops = Operators(sys_)
        y = undrained_jump(ops, initial_state(sys_).y, 0.0)
        past = [(0.0, y)]
        for k, t in enumerate(np.linspace(10.0, 100.0, 10), 1):
            past = [(t, method.step(ops, past, t, k))]
        assert ops.linear.n_factorizations == 2


@pytest.mark.parametrize("element", ["q4", "t6"])
def test_perpendicular_frictionless_plates_sharing_a_corner_make_a_drained_biaxial_test(element):
    """Plates on the right (u_x) and on the top (u_y) share the corner node, which carries
    both ties; drained (c = 0 on both faces) the stress is uniform and exact: σ_xx = S_x,
    σ_yy = S_y, and each plate moves by its exact strain times the side (plane strain,
    Hooke's law inverted by hand), its force recovered from the state."""
    from hydrolab.post import stress
    m = Material()
    sx, sy = -2e4, 5e3                                             # Pa
    p = Problem(rectangle(A, A, 2, 2, element), get(element), m,
                dirichlet=rollers("left", "bottom") + (Dirichlet("c", "right", 0.0), Dirichlet("c", "top", 0.0)),
                plates=(plate("right", "ux", step(sx * A)), plate("top", "uy", step(sy * A))))
    *_, (t, s) = integrate(p, np.linspace(0.0, 60 * A**2 / m.D, 121), "backward-euler")
    lam2, lam = m.lam + 2 * m.mu, m.lam
    det = lam2**2 - lam**2
    exx, eyy = (lam2 * sx - lam * sy) / det, (lam2 * sy - lam * sx) / det
    system = assemble_system(p)
    assert np.allclose(plate_displacements(system, s.u), [exx * A, eyy * A], rtol=1e-8, atol=0)
    assert np.allclose(plate_forces(system, s.u, s.c, t), [sx * A, sy * A], rtol=1e-8, atol=0)
    pts = np.array([[0.3 * A, 0.7 * A], [0.8 * A, 0.15 * A]])
    assert np.allclose(stress(p, s.u, s.c, pts), [[sx, sy, 0.0]] * 2, rtol=0, atol=1e-8 * abs(sx))
