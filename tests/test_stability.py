"""The atlas of hard cases: each test asserts the measured failure of the naive choice and the
bound met by the remedy (numbers from hydrolab.verify.stability)."""
import dataclasses
import inspect
import warnings
from pathlib import Path

import numpy as np
import pytest

from pages import flat

from hydrolab import Material
from hydrolab.verify import stability as st
from hydrolab.solve.bounds import MonotonicityWarning, line2_bound
from hydrolab.problem import layer
from hydrolab.solve import bounds, integrate
from hydrolab.problem import assemble_system

EPS = np.finfo(float).eps


def test_crank_nicolson_oscillates_after_a_step_load_and_the_remedies_damp_it():
    cn = st.step_load_extremes("crank-nicolson", 40, 10.0)
    # high modes have amplification (1 − λΔt/2)/(1 + λΔt/2) → −1: overshoot, slow decay
    assert cn["overshoot"] > 0.1 and cn["sign_changes"] >= 30 and cn["decay_per_step"] > 0.8
    for remedy in (st.step_load_extremes("crank-nicolson", 40, 10.0, startup=2),
                   st.step_load_extremes("bdf2", 40, 10.0)):
        assert remedy["overshoot"] <= 1e-12 and remedy["undershoot"] <= 1e-12
        assert remedy["sign_changes"] < 10


def test_tr_bdf2_keeps_its_order_after_a_sudden_load_where_crank_nicolson_does_not():
    r = st.sudden_load_orders()
    e, rate = r["errors"], r["rates"]
    # L-stable, second order: the fitted order over 20, 40, 80 steps is 2 within 0.15 (the
    # next term of the error expansion); Crank–Nicolson's undamped modes leave it far below
    assert abs(rate["tr-bdf2"] - 2) <= 0.15 and abs(rate["bdf2"] - 2) <= 0.15
    assert abs(rate["backward-euler"] - 1) <= 0.1
    assert e["crank-nicolson"][0] > 30 * e["tr-bdf2"][0]
    # same steps: TR-BDF2's error constant is below BDF2's (two stages per step)
    assert all(a < b for a, b in zip(e["tr-bdf2"], e["bdf2"]))
    readme = flat("conventions")
    quoted = (f"its measured order is {rate['tr-bdf2']:.2f} and its error at 10 steps "
              f"{e['tr-bdf2'][0]:.1e} against BDF2's {e['bdf2'][0]:.1e} and Crank–Nicolson's "
              f"{e['crank-nicolson'][0]:.2g}")
    assert quoted in readme
    big = st.step_load_extremes("tr-bdf2", 40, 10.0)     # Δt = 10 h²/D: CN overshoots 24 %
    assert big["overshoot"] <= 1e-12 and big["undershoot"] <= 1e-12 and big["sign_changes"] < 10


def test_consistent_capacity_threshold_equals_the_derived_bound():
    r = st.first_negative_step()
    # bisection to 60 halvings of log Δt: the measured threshold is the derived one
    assert r["measured"] == pytest.approx(r["derived"], rel=1e-6)
    assert r["derived"] == pytest.approx(r["h2_over_D"] * (1 / 6 + M_A / 4), rel=1e-12)


M_A = -Material().chi * Material().RTc0 / Material().oedometric


@pytest.mark.parametrize("convention", ["swelling", "printed"])
@pytest.mark.parametrize("element", ["line2", "line3"])
def test_slowest_discrete_mode_decays_at_the_effective_diffusivity(element, convention):
    """The layer's slowest mode, from the assembled matrices with u eliminated: rate
    (π/2L)² D/S, S = 1 + a with a = −χRTc0/(λ+2μ).  Linear elements: equilibrium makes each
    element's strain follow its mean c, so the storage is X + a·(h/4)[[1, 1], [1, 1]] per
    element; with θ = kh the Fourier symbols give the relative eigenvalue error
    θ²[(1/6 + a/4)/(1 + a) − 1/12] + O(θ⁴) (a = 0: the classical (kh)²/12).  Quadratic
    elements: O(θ⁴), below 1e-6 here."""
    import scipy.linalg as sla
    from hydrolab.problem import assemble_system
    m = Material(convention=convention)
    s = assemble_system(layer(m, 1e-3, 32, element, c_b=0.0))
    n = s.n_u
    fixed = s.fixed()
    free_u, free_c = np.setdiff1d(np.arange(n), fixed[fixed < n]), np.setdiff1d(np.arange(n), fixed[fixed >= n] - n)
    k = s.K_s.toarray()[np.ix_(free_u, free_u)]
    mm = s.M.toarray()[np.ix_(free_u, free_c)]
    storage = s.X.toarray()[np.ix_(free_c, free_c)] + s.storage_coupling * mm.T @ np.linalg.solve(k, -s.coupling * mm)
    rate = sla.eigh(s.K_c.toarray()[np.ix_(free_c, free_c)], storage, eigvals_only=True)[0]
    lam, mu = m.E * m.nu / ((1 + m.nu) * (1 - 2 * m.nu)), m.E / (2 * (1 + m.nu))
    expected = (np.pi / 2e-3) ** 2 * m.D / (1 - m.chi * m.RT * m.c0 / (lam + 2 * mu))
    if element == "line2":
        a, theta = -m.chi * m.RT * m.c0 / (lam + 2 * mu), np.pi / 64
        expected *= 1 + theta**2 * ((1 / 6 + a / 4) / (1 + a) - 1 / 12)
    assert rate == pytest.approx(expected, rel=1e-6)          # the O(θ⁴) rest: ~1e-7


def test_lumping_is_monotone_and_what_it_costs():
    naive = st.discontinuous_initial("consistent")
    remedy = st.discontinuous_initial("lumped")
    assert naive["min"] < -0.01 * 441 and naive["max"] > 1.01 * 441      # Gibbs-like overshoot
    assert remedy["min"] >= -1e3 * EPS * 441 and remedy["max"] <= 441 * (1 + 1e3 * EPS)
    cost = st.lumping_cost()
    # both first order in h² at this mesh; lumping changes the error by less than a factor 2
    assert 0.5 < cost["lumped"] / cost["consistent"] < 2.0


def test_small_steps_with_consistent_capacity_warn_and_name_the_remedy():
    p = layer(c_b=10.0, n_el=20)
    h = 1e-3 / 20
    bound = line2_bound(p.material, h)
    with pytest.warns(MonotonicityWarning, match="capacity='lumped'"):
        list(integrate(p, [0.0, 0.5 * bound]))
    with warnings.catch_warnings():
        warnings.simplefilter("error", MonotonicityWarning)
        list(integrate(p, [0.0, 2.0 * bound]))                            # above the bound: silent
        assert 0.5 * bound >= line2_bound(p.material, h, capacity="lumped")
        list(integrate(p, [0.0, 0.5 * bound], capacity="lumped"))          # lumped: its own bound


def test_the_warning_fires_only_after_a_sudden_load():
    """The bound excludes the overshoot of a layer thinner than a cell, which only a sudden
    load makes.  Steps below it: after c_b applied at once (initial c = 0), warned, naming
    the load and its time; the same steps under a ramp of c_b from the initial value (no
    jump) or with the initial field already at c_b, silent; small steps that begin later
    than one bound after the load, silent; a staircase's later jump, warned at its time."""
    from hydrolab.problem import ramp, staircase
    h = 1e-3 / 20
    bound = line2_bound(layer().material, h)
    small = np.arange(0.0, 20.5) * 0.5 * bound
    with pytest.warns(MonotonicityWarning, match=r"here dirichlet\[1\] \(c on 'right'\) at t = 0 s"):
        list(integrate(layer(c_b=10.0, n_el=20), small))
    late = np.r_[0.0, 4 * bound, 8 * bound, 8 * bound + small[1:]]
    with warnings.catch_warnings():
        warnings.simplefilter("error", MonotonicityWarning)
        list(integrate(layer(c_b=ramp(10.0, duration=10 * bound), n_el=20), small))
        list(integrate(layer(c_b=10.0, n_el=20, initial_c=10.0), small))
        list(integrate(layer(c_b=10.0, n_el=20), late))
    stairs = staircase(10.0, 4 * bound, 2)                # jumps just after 0 and 4 bounds
    grid = np.r_[0.0, 2 * bound, 4 * bound, 4 * bound + small[1:5]]
    with pytest.warns(MonotonicityWarning, match=r"at t = %.4g s" % (4 * bound)):
        list(integrate(layer(c_b=stairs, n_el=20), grid))


def test_a_sudden_traction_counts_as_a_sudden_load():
    """A traction step changes c at once through the coupling (the undrained response); with
    the surface held at c = 0 the layer there is as sharp as after a concentration step."""
    from hydrolab.problem import step
    h = 1e-3 / 20
    bound = line2_bound(layer().material, h)
    with pytest.warns(MonotonicityWarning, match=r"here traction\[0\] \(on 'right'\) at t = 0 s"):
        list(integrate(layer(c_b=0.0, traction=step(-1e3), n_el=20), [0.0, 0.5 * bound]))


@pytest.mark.parametrize("kind", ["plate", "displacement"])
def test_a_sudden_plate_force_or_displacement_counts_as_a_sudden_load(kind):
    """A plate's force or a prescribed displacement that jumps is as sudden as a traction
    (the same undrained response; before, the warning's rule left them out while the
    adaptive stepper restarted at them: two rules for one fact)."""
    import dataclasses
    from hydrolab.problem import Dirichlet, RigidPlate, step
    from hydrolab.solve.adaptive import load_jumps
    from hydrolab.solve.bounds import sudden_loads
    h = 1e-3 / 20
    bound = line2_bound(layer().material, h)
    base = layer(c_b=0.0, n_el=20)
    if kind == "plate":
        p = dataclasses.replace(base, tractions=(), plates=(RigidPlate("right", "u", step(-1e3)),))
        name = r"plate\[0\] \(on 'right'\)"
    else:
        p = dataclasses.replace(base, tractions=(), dirichlet=base.dirichlet + (
            Dirichlet("u", "right", step(-1e-6)),))
        name = r"dirichlet\[2\] \(u on 'right'\)"
    assert [t for t, *_ in sudden_loads(p)] == load_jumps(p) == [0.0]    # one rule
    with pytest.warns(MonotonicityWarning, match=rf"here {name} at t = 0 s"):
        list(integrate(p, [0.0, 0.5 * bound]))


def test_a_closed_body_under_a_sudden_load_is_not_warned_about():
    """With no boundary held at its concentration the undrained response stays uniform (no
    layer to overshoot): a sudden traction on a closed layer is silent at any step."""
    import dataclasses
    from hydrolab.problem import step
    h = 1e-3 / 20
    bound = line2_bound(layer().material, h)
    p = layer(traction=step(-1e3), n_el=20)
    assert not any(d.field == "c" for d in p.dirichlet)
    with warnings.catch_warnings():
        warnings.simplefilter("error", MonotonicityWarning)
        list(integrate(p, [0.0, 0.5 * bound]))
    held = dataclasses.replace(p, dirichlet=layer(c_b=0.0, n_el=20).dirichlet)
    with pytest.warns(MonotonicityWarning, match=r"here traction\[0\]"):
        list(integrate(held, [0.0, 0.5 * bound]))


def _example1_plate():
    from hydrolab.fem.elements import get
    from hydrolab.mesh import rectangle
    from hydrolab.problem import Dirichlet, Problem
    mesh = rectangle(22e-3, 4e-3, 22, 4, "q4")
    bcs = (Dirichlet("ux", "bottom", 0.0), Dirichlet("uy", "bottom", 0.0),
           *(Dirichlet("c", side, 20.0) for side in ("left", "right", "top")))
    return Problem(mesh, get("q4"), Material(), dirichlet=bcs)


def _overshoot(p, times, scheme="backward-euler", capacity="consistent", load=None):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MonotonicityWarning)
        states = list(integrate(p, times, scheme, capacity=capacity))[1:]
    load = load or 20.0                                   # Example 1's concentration
    return max(max(-s.c.min(), s.c.max() - load) / load for _, s in states)


def test_the_2d_warning_says_the_coupled_solution_can_leave_the_load_range():
    """Example 1 refined with lumped capacity (mesh x1, x2, x2, x4 per direction; steps x1, x1,
    x4, x4; measured once, too slow for the suite): the lowest c is -2.496, -2.476, -2.716,
    -2.717 mol/m³ under loads of 0 to 100, converging to a nonzero value; so in 2D leaving the
    load range is not by itself the scheme's fault, and the warning must not say it is."""
    p = _example1_plate()
    bound = bounds.monotone_step_bound(*(lambda s: (s.X, s.K_c))(assemble_system(p)),
                                       bounds.storage(p.material))
    with pytest.warns(MonotonicityWarning, match=r"predicted \d.* % of the jump.*coupled "
                      "solution itself can leave"):
        list(integrate(p, [0.0, 0.1 * bound]))


def test_the_bound_read_off_one_pattern_is_the_bound_by_indexing():
    """X and K_c of one sparsity plan: the bound read off K_c's data in X's order equals the
    one found by indexing K_c at X's off-diagonal entries (a K_c in another format)."""
    p = _example1_plate()
    s = assemble_system(p)
    fast = bounds.monotone_step_bound(s.X, s.K_c, bounds.storage(p.material))
    indexed = bounds.monotone_step_bound(s.X, s.K_c.tocoo(), bounds.storage(p.material))
    assert np.isfinite(fast) and fast > 0 and fast == indexed


def test_the_2d_estimate_with_its_margin_is_not_below_the_measured_overshoot():
    """The 2D prediction (the 1D model scaled to the bound, × MARGIN_2D) on Example 1's plate,
    one to three backward-Euler steps of 0.001 to 0.9 bounds: never below what the run shows,
    and the largest measured / model ratio is the one the conventions page and the margin's comment
    quote (so the margin is needed and enough)."""
    p = _example1_plate()
    s = assemble_system(p)
    bound = bounds.monotone_step_bound(s.X, s.K_c, bounds.storage(p.material))
    ratios = []
    for fraction in (0.001, 0.01, 0.1, 0.5, 0.9):
        dt = fraction * bound
        for n in (1, 3):
            measured = _overshoot(p, dt * np.arange(n + 1))
            predicted = bounds.predicted_overshoot(p, [dt] * n, bound, 1.0, "consistent")
            assert measured <= predicted, (fraction, n)
            ratios.append(bounds.MARGIN_2D * measured / predicted)
    assert 1.0 < max(ratios) <= bounds.MARGIN_2D
    readme = flat("conventions")
    assert f"up to {max(ratios):.1f} times the model's" in readme
    assert f"×{bounds.MARGIN_2D:g} the model" in readme
    assert f"{100 * bounds.THRESHOLD:g} % of the jump" in readme
    assert f"up to {max(ratios):.1f} times" in inspect.getsource(bounds)


def test_no_shipped_scene_warns():
    """The conventions page's promise: every scene in scenes/ is silent (the warning means something)."""
    from hydrolab.io.scene import Scene
    from hydrolab.solve.stepping import make_scheme
    for path in sorted((Path(__file__).parents[1] / "scenes").glob("*.toml")):
        sc = Scene.from_toml(path)
        o = sc.integrator_options()
        with warnings.catch_warnings():
            warnings.simplefilter("error", MonotonicityWarning)
            bounds.warn_if_not_monotone(assemble_system(sc.problem, o["capacity"]), sc.times(),
                                        make_scheme(o["scheme"], o.get("theta")).theta,
                                        o["capacity"])


@pytest.mark.parametrize("scheme, theta", [("backward-euler", 1.0), ("crank-nicolson", 0.5)])
@pytest.mark.parametrize("capacity", ["consistent", "lumped"])
def test_the_1d_predicted_overshoot_is_the_runs(scheme, theta, capacity):
    """In 1D (linear elements) the model line is the layer with u eliminated cell by cell: its
    overshoot after one and after five steps is the run's to 5 digits (the far end, 40 cells
    away, is at rest to round-off)."""
    p = layer(c_b=10.0, n_el=40)
    bound = line2_bound(p.material, 1e-3 / 40, theta, capacity)
    for fraction in (0.01, 0.1, 0.6):
        dt = fraction * bound
        for n in (1, 5):
            measured = _overshoot(p, dt * np.arange(n + 1), scheme, capacity, load=10.0)
            predicted = bounds.predicted_overshoot(p, [dt] * n, bound, theta, capacity)
            assert predicted == pytest.approx(measured, rel=1e-5)


def test_steps_below_the_bound_whose_overshoot_is_small_are_not_warned_about():
    """Below the bound but predicted under THRESHOLD of the jump: silent; the message of a
    warned run states the predicted size, which is the run's."""
    p = layer(c_b=10.0, n_el=20)
    bound = line2_bound(p.material, 1e-3 / 20)
    near = [0.0, 0.99 * bound]
    assert bounds.predicted_overshoot(p, np.diff(near), bound, 1.0, "consistent") < bounds.THRESHOLD
    with warnings.catch_warnings():
        warnings.simplefilter("error", MonotonicityWarning)
        list(integrate(p, near))
    far = 0.1 * bound * np.arange(6)                     # 0.85 % after one step, 2.2 % after 5
    size = _overshoot(p, far, load=10.0)
    with pytest.warns(MonotonicityWarning, match=f"predicted {100 * size:.2g} % of the jump"):
        list(integrate(p, far))


def test_printed_convention_near_its_bound():
    r = st.printed_near_bound()
    storages = [row["storage"] for row in r["rows"]]
    conds = [row["cond"] for row in r["rows"]]
    # the assembled storage (u eliminated) has the continuum S = 1 − f as its smallest
    # eigenvalue: a uniform c is an exact discrete mode; ~1e3 ulps of round-off per 1/S
    assert storages == pytest.approx([0.5, 0.1, 0.01, 0.001], abs=1e-12)
    assert all(b > a for a, b in zip(conds, conds[1:]))                  # conditioning worsens
    assert conds[-1] > 50 * conds[0]
    assert r["refused"].startswith("ill-posed")                          # beyond: refused
    blow = st.unguarded_blow_up()                                         # tiny, guard bypassed
    assert blow["growth"] > 1.2 and blow["max_c"][-1] > 1e4


def test_nan_in_a_step_is_named():
    from hydrolab.solve import check_finite
    y = np.zeros(6)
    y[4] = np.nan
    with pytest.raises(FloatingPointError, match=r"^step 7 \(t = 3.5 s\): 1 non-finite value\(s\) in c"):
        check_finite(y, 3, 7, 3.5)


def test_finite_values_whose_sum_overflows_pass_and_an_inf_is_named():
    """Finite values pass however large (their sum overflows: the check reads each value,
    not a sum), and an infinite displacement is named."""
    from hydrolab.solve import check_finite
    y = np.full(6, 1e308)
    with np.errstate(over="ignore"):
        assert not np.isfinite(y.sum())
    check_finite(y, 3, 2, 1.0)
    y[1] = -np.inf
    with pytest.raises(FloatingPointError, match=r"^step 2 \(t = 1 s\): 1 non-finite value\(s\) in u"):
        check_finite(y, 3, 2, 1.0)


def test_volumetric_locking_and_its_remedies():
    r = st.locking()
    q4, sri, q9 = r["errors"]["q4"], r["errors"]["q4 selective"], r["errors"]["q9"]
    assert q4[-1] > 0.9 and q4[-1] > 10 * q4[0]          # Q4 locks as ν → 1/2
    assert max(sri) < 1.1 * min(sri)                       # selective integration does not
    assert max(q9) < 0.05                                  # Q9 stays accurate


def test_selective_q4_converges_at_nearly_incompressible_nu():
    errs = []
    for n in (8, 16, 32):
        r = st.locking(nus=(0.4999,), n=n)
        errs.append(r["errors"]["q4 selective"][0])
    from hydrolab.post import fit_rate
    assert abs(fit_rate([1 / 8, 1 / 16, 1 / 32], errs) - 2.0) <= 0.15


def test_high_aspect_ratio_keeps_accuracy_but_not_conditioning():
    rows = st.aspect_ratio()["rows"]
    errs = [r["error"] for r in rows]
    assert max(errs) - min(errs) <= 1e-9 * max(errs)       # uniaxial strain: 1D error whatever the plate
    conds = [r["cond"] for r in rows]
    assert conds[-1] > 1e4 * conds[0]                       # ~ aspect²: 1e3 → ~1e6 worse


def test_grading_towards_the_load_helps_at_a_conditioning_cost():
    rows = st.graded()["rows"]
    assert rows[1]["error"] < 0.5 * rows[0]["error"]
    assert rows[2]["cond"] > rows[1]["cond"] > rows[0]["cond"]


def test_one_huge_step_reaches_the_steady_state():
    r = st.steady_in_one_step()
    # the slowest mode decays by 1/(1 + λ1 Δt) = 1/(1 + π²/4 · 1e6 · D_eff/D) ≈ 5.5e-7
    assert r["c_error"] < 2e-6 and r["u_error"] < 2e-6


def test_ten_thousand_steps_no_drift_energy_bounded():
    r = st.long_run()
    assert r["drift"] <= 1e-11                     # 1e4 steps of round-off, each ~eps (1 + ΔtD/h²)
    assert r["energy_rise"] <= 1e-12 and r["energy_ratio"] < 1.0


def test_stability_map_orders_the_schemes():
    m = st.stability_map(ratios=(0.03, 0.3, 3.0, 30.0), n_steps=20)
    c = m["curves"]
    # lumped: monotone above its own bound a h²/(4D) ≈ 0.09 h²/D, and far better below it
    assert max(c["backward-euler, lumped"][1:]) <= 1e-12
    assert c["backward-euler, lumped"][0] < 0.5 * c["backward-euler, consistent"][0]
    assert c["backward-euler, consistent"][0] > 1e-3          # small Δt: consistent overshoots
    assert c["crank-nicolson, consistent"][-1] > 0.1          # large Δt: CN oscillates
    assert c["crank-nicolson +2 BE, consistent"][-1] <= 1e-12


def test_overflowing_run_stops_with_the_guard_not_a_warning():
    """Run the ill-posed tiny case until it overflows: the guard names the step and field,
    and no NumPy RuntimeWarning comes before it (the guard's own check reads the values
    without arithmetic on them)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        r = st.unguarded_blow_up(n_steps=2000)
    assert r["error"].startswith("step ") and "non-finite value(s) in c" in r["error"]


def test_a_sudden_traction_on_a_plate_is_seen_in_each_component():
    """In 2D a traction is a pair (t_x, t_y); a step in either component is a sudden load."""
    from hydrolab.fem.elements import get
    from hydrolab.mesh import rectangle
    from hydrolab.problem import Dirichlet, Problem, step, traction
    mesh = rectangle(4e-3, 2e-3, 8, 4, "q4")
    bcs = (Dirichlet("ux", "bottom", 0.0), Dirichlet("uy", "bottom", 0.0), Dirichlet("c", "top", 0.0))
    p = Problem(mesh, get("q4"), Material(), dirichlet=bcs, tractions=(traction("top", 0.0, step(-1e3)),))
    s = assemble_system(p)
    bound = bounds.monotone_step_bound(s.X, s.K_c, bounds.storage(p.material))
    with pytest.warns(MonotonicityWarning, match=r"here traction\[0\] \(on 'top'\) at t = 0 s"):
        list(integrate(p, [0.0, 0.1 * bound]))
    steady = Problem(mesh, get("q4"), Material(), dirichlet=bcs, tractions=(traction("top", 0.0, -1e3),))
    with warnings.catch_warnings():
        warnings.simplefilter("error", MonotonicityWarning)       # applied at t = 0: no jump
        list(integrate(steady, [0.0, 1.0]))


def test_one_rule_finds_a_sudden_load_of_every_form():
    """The undrained start, the warning and the adaptive restarts share bounds.sudden_loads:
    a step time function (at the run's first time too), a plain function of t and a Field
    that jump just after the first time, and a body force, are all mechanical jumps there;
    a continuous ramp is none."""
    from hydrolab.problem import Field, Traction, ramp, step
    from hydrolab.solve.integrate import mechanical_jump
    base = layer(c_b=0.0, n_el=4)
    cases = {"step": (step(-1e3, start=5.0), 5.0), "function": (lambda t: -1e3 * (t > 0), 0.0),
             "field": (Field(lambda p, t: np.full(len(p), -1e3 * (t > 2.0))), 2.0),
             "ramp": (ramp(-1e3, duration=10.0), 0.0)}
    for name, (value, t0) in cases.items():
        p = dataclasses.replace(base, tractions=(Traction("right", value),))
        found = [t for t, label, mech in bounds.sudden_loads(p, t0) if mech]
        assert found == ([] if name == "ramp" else [t0]), name
        assert mechanical_jump(assemble_system(p), t0) == (name != "ramp"), name
    pushed = dataclasses.replace(base, body_force=Field(lambda p, t: np.full(len(p), 1e6 * (t > 0))))
    assert bounds.sudden_loads(pushed) == [(0.0, "the body force", True)]


def _figure_problems(name: str) -> list:
    """The problems an element's measured overshoot is measured on (its docstring): Example
    1's plate, the same plate distorted (amplitude 0.02, inside every element's limit) and the
    same section as a body of revolution (c held on its outer face and top); for Q4 the cells
    on which it takes this path (longer one way than the other, and the body of revolution,
    whose bound is infinite; the distorted square cells keep a finite bound and the estimate)."""
    from hydrolab.fem.elements import get
    from hydrolab.mesh import rectangle
    from hydrolab.mesh.transform import distorted
    from hydrolab.problem import Dirichlet, Problem
    if name == "line3":
        return [layer(c_b=10.0, n_el=n, element=name) for n in (8, 20)]
    bcs = _example1_plate().dirichlet
    ring = (Dirichlet("uy", "bottom", 0.0), Dirichlet("ux", "left", 0.0),        # u_r = 0 on the axis
            *(Dirichlet("c", side, 20.0) for side in ("right", "top")))
    plate = lambda nx, ny, move=lambda m: m: Problem(move(rectangle(22e-3, 4e-3, nx, ny, name)), get(name),
                                                     Material(), dirichlet=bcs)
    body = Problem(rectangle(22e-3, 4e-3, 22, 4, name), get(name), Material(), dirichlet=ring,
                   plane="axisymmetric")
    if name == "q4":
        return [plate(44, 4), plate(22, 8), body]
    return [plate(22, 4), plate(22, 4, lambda m: distorted(m, 0.02)), body]


@pytest.mark.parametrize("name", ["t3", "q8", "t6", "q9", "q4", "line3"])
def test_an_element_the_model_does_not_describe_quotes_its_measured_overshoot(name):
    """The model line is of linear cells: on quadratic cells (line3, Q8, Q9, T6) it does not
    bound the overshoot (on Q9, whose bound is finite, the estimate said 1.4 % where 4.9 %
    was measured), and on T3's right triangles and elongated Q4 cells no step makes S X +
    θΔt K_c monotone (the bound is infinite: before, silent).  So the warning quotes what was
    measured: one to three backward-Euler steps of 0.001 to 0.9 of the reference bound (linear
    cells of the cell size; five times it on a body of revolution, where steps of 2 plane
    bounds still let 3-4 % through), on the plate, the plate distorted and the body of
    revolution, the largest overshoot equal to the element's figure to its two digits (above
    the threshold; on the plate alone it was 4.8, 3.6, 6.1, 5.8 and 3.4 % for T3, Q8, T6, Q9 and
    Q4); steps of 2 and 10 reference bounds stay below the threshold (as the message says); a
    run with a sudden load and a smaller step warns once, saying so, on the plate and on the
    body."""
    from hydrolab.fem.elements import get
    problems = _figure_problems(name)
    load = 10.0 if name == "line3" else 20.0
    if name in ("t3", "q4"):
        for p in problems[:2] if name == "t3" else problems:
            s = assemble_system(p)
            assert np.isinf(bounds.monotone_step_bound(s.X, s.K_c, bounds.storage(p.material)))
    measure = lambda fractions: max(_overshoot(p, f * bounds.reference_bound(p, 1.0) * np.arange(n + 1),
                                               load=load)
                                    for p in problems for f in fractions for n in (1, 3))
    figure = get(name).overshoot
    assert float(f"{measure((0.001, 0.01, 0.1, 0.5, 0.9)):.2g}") == figure
    assert figure > bounds.THRESHOLD > measure((2.0, 10.0))
    for p in problems[:1] + problems[-1:] * (name != "line3"):    # a plate and the body of revolution
        bound = bounds.reference_bound(p, 1.0)
        with warnings.catch_warnings(record=True) as seen:
            warnings.simplefilter("always")
            list(integrate(p, [0.0, 0.1 * bound, 0.2 * bound]))
            list(integrate(p, [0.0, 2 * bound, 4 * bound]))
        said = [str(w.message) for w in seen if issubclass(w.category, MonotonicityWarning)]
        assert len(said) == 1 and f"up to {100 * figure:.2g} % of the jump" in said[0]
        assert f"on {name} cells" in said[0] and "here dirichlet" in said[0]
    readme = flat("conventions")
    assert f"{100 * figure:.2g} % ({name.upper()}" in readme


def test_the_reference_bound_of_square_cells_is_the_plates_own():
    p = _example1_plate()
    s = assemble_system(p)
    assert bounds.reference_bound(p, 1.0) == pytest.approx(
        bounds.monotone_step_bound(s.X, s.K_c, bounds.storage(p.material)), rel=1e-12)
    line = layer(n_el=20, element="line2")
    assert bounds.reference_bound(line, 0.5) == pytest.approx(
        bounds.line2_bound(line.material, 1e-3 / 20, 0.5), rel=1e-12)


def _undrained_start(scene: str, element: str, cells: int, capacity: str = "consistent"):
    """The state at t = 0 (the undrained start) of a Terzaghi column: (max c, c at the far
    end), mol/m³."""
    import copy
    from hydrolab.io.scene import Scene
    data = copy.deepcopy(Scene.from_toml(Path(__file__).parents[1] / "scenes" / f"{scene}.toml").data)
    data["geometry"]["element"] = element
    data["geometry"]["ny" if "ny" in data["geometry"] else "n_el"] = cells
    sc = Scene(data)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MonotonicityWarning)      # the steps' own, not this start's
        _, s0 = next(iter(integrate(sc.problem, sc.times()[:2],
                                    **{**sc.integrator_options(), "capacity": capacity})))
    far = np.argmin(sc.problem.mesh.nodes[:, -1])              # the base, far from the face
    return s0.c.max(), s0.c[far]


@pytest.mark.parametrize("capacity", ["consistent", "lumped"])
def test_the_undrained_start_overshoots_beside_a_drained_face_by_a_fixed_fraction(capacity):
    """The zero-length undrained step keeps every node's content, so beside a face held at
    c = 0 the capacity's positive off-diagonal pushes the next node up: on linear cells
    c_k = c_u (1 − r^k), r the root in (−1, 0) of o r² + d r + o = 0 (o, d the capacity's
    off-diagonal and interior diagonal per h, u eliminated: 1/6 + a/4, 2/3 + a/2 consistent;
    a/4, 1 + a/2 lumped), so the overshoot 1 − r does not shrink with h (16 and 64 cells),
    and the Q4 column is the line2 layer.  The scenes page quotes the fractions."""
    a = Material().swelling_strain
    o, d = (1 / 6 + a / 4, 2 / 3 + a / 2) if capacity == "consistent" else (a / 4, 1 + a / 2)
    r = (-d + np.sqrt(d * d - 4 * o * o)) / (2 * o)
    for scene, element in (("gallery_terzaghi_1d", "line2"), ("gallery_terzaghi_2d", "q4")):
        for cells in (16, 64):
            top, c_u = _undrained_start(scene, element, cells, capacity)
            assert top / c_u == pytest.approx(1 - r, rel=1e-7)
    readme = flat("scenes")
    assert f"{100 * -r:.0f} % {capacity}" in readme


def test_the_undrained_start_overshoot_of_each_plane_element_is_the_scenes_pages():
    readme = flat("scenes")
    for element in ("q9", "q8", "t3", "t6"):
        fractions = [(lambda m, c: m / c - 1)(*_undrained_start("gallery_terzaghi_2d", element, n))
                     for n in (16, 64)]
        assert abs(fractions[0] - fractions[1]) < 1e-3                  # not shrinking with h
        assert f"{100 * fractions[1]:.0f} % ({element.upper()}" in readme


@pytest.mark.parametrize("scene, element, cells", [("gallery_terzaghi_1d", "line2", 16),
                                                   ("gallery_mandel", "q4", 8)])
def test_the_undrained_start_is_the_limit_of_a_vanishing_first_step(scene, element, cells):
    """The undrained start (its spike beside a drained face included) is the state the
    semi-discrete system reaches as t → 0+: one backward-Euler step of 1e-9 of the bound
    that meets the load itself ("smeared") lands on it to 1e-6 of c_i (the difference is of
    the step's order, ~1e-9).  The two alternatives, measured once while choosing (Mandel,
    8/16/32 Q4, 640 BDF2 steps; neither is shipped): the closed body's response kept at t = 0 and drained by the first step
    gives the same errors (5.4e-3, 1.3e-3, 3.3e-4) but moves the spike into the first steps
    (33 % at 0.01 of the bound on line2); the nodal values of the exact t0+ state (c_i inside,
    the face's value on it) are monotone but lose the face cells' ions at once, and Mandel's
    centre c then converges at first order (1.2e-2, 5.3e-3, 2.7e-3)."""
    import copy
    from hydrolab.io.scene import Scene
    data = copy.deepcopy(Scene.from_toml(Path(__file__).parents[1] / "scenes" / f"{scene}.toml").data)
    data["geometry"]["element"] = element
    data["geometry"]["n_el" if "n_el" in data["geometry"] else "nx"] = cells
    p = Scene(data).problem
    s = assemble_system(p)
    tiny = 1e-9 * bounds.monotone_step_bound(s.X, s.K_c, bounds.storage(p.material))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MonotonicityWarning)
        (_, start), _ = integrate(p, [0.0, tiny], "backward-euler", jump="undrained")
        _, (_, first) = integrate(p, [0.0, tiny], "backward-euler", jump="smeared")
    c_i = np.median(start.c)
    assert start.c.max() > 1.1 * c_i                   # the spike is there, in both
    assert np.abs(first.c - start.c).max() <= 1e-6 * c_i


@pytest.mark.parametrize("scene", ["gallery_cryer", "gallery_cylinder", "gallery_mandel",
                                   "gallery_mandel_distorted", "gallery_terzaghi_2d"])
def test_after_an_undrained_start_the_small_steps_add_nothing_to_its_spike(scene):
    """Why a mechanical jump is not warned about on cells the model line does not describe
    (Q9, and Q4 on the disc or distorted, whose bound is infinite): on each gallery scene,
    over its own steps within two bounds of linear cells of its cell size (the first
    16 to 29 of them below the bound), the largest c is the undrained start's (its spike
    beside the drained face) and c never goes below the face's 0."""
    from hydrolab.io.scene import Scene
    sc = Scene.from_toml(Path(__file__).parents[1] / "scenes" / f"{scene}.toml")
    t = sc.times()
    t = t[t <= 2 * bounds.reference_bound(sc.problem, 1.0)]
    assert (np.diff(t) < bounds.reference_bound(sc.problem, 1.0)).sum() >= 10
    with warnings.catch_warnings():
        warnings.simplefilter("error", MonotonicityWarning)          # and none is given
        states = [s.c for _, s in integrate(sc.problem, t, **sc.integrator_options())]
    top = states[0].max()
    assert max(c.max() for c in states[1:]) <= top * (1 + 1e-12)
    assert min(c.min() for c in states) >= -1e-12 * top
