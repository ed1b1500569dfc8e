"""Where two features meet, the combination is either verified or refused before any work,
with a message naming both parts."""
from pathlib import Path

import numpy as np
import pytest

from hydrolab import Material
from hydrolab.fem.elements import get
from hydrolab.io.scene import Scene
from hydrolab.mesh import line
from hydrolab.problem import Problem

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("plane", ["axisymmetric", "stress", "strain"])
def test_a_plane_on_a_line_mesh_is_refused_not_dropped(plane):
    with pytest.raises(ValueError, match=rf"plane = '{plane}' is out of range for a 1D mesh"):
        Problem(line(1e-3, 4), get("line2"), Material(), plane=plane)


def test_a_plane_in_a_1d_scene_is_refused_not_dropped(tmp_path):
    scene = ROOT / "scenes" / "example2_reduced_1d.toml"
    text = scene.read_text().replace("[material]\n", '[material]\nplane = "axisymmetric"\n', 1)
    path = tmp_path / "s.toml"
    path.write_text(text)
    with pytest.raises(ValueError, match=r"material: plane = 'axisymmetric' is out of range for a 1D geometry"):
        Scene.from_toml(path)


def test_a_line_search_that_never_passes_keeps_its_best_trial_not_its_last():
    from types import SimpleNamespace

    from hydrolab.solve.newton import NonlinearOperators
    norms = {1.0: 3.0, 0.5: 1.5, 0.25: 1.2, 0.125: 1.1, 1 / 16: 1.3, 1 / 32: 1.6, 1 / 64: 1.9}
    fake = SimpleNamespace(linear=SimpleNamespace(free=np.array([0])))
    residual = lambda trial: np.array([norms[trial[0]]])      # ‖R‖ as a function of α
    y, r = NonlinearOperators._search(fake, np.zeros(1), np.ones(1), np.array([1.0]),
                                      residual, line_search=True)
    assert y[0] == 0.125 and r[0] == 1.1               # none fell below ‖R0‖ = 1: the best
    y, _ = NonlinearOperators._search(fake, np.zeros(1), np.ones(1), np.array([4.0]),
                                      residual, line_search=True)
    assert y[0] == 1.0                                  # the full step passes at once


@pytest.mark.parametrize("scheme", ["backward-euler", "crank-nicolson", "bdf2", "paper-corrected"])
def test_every_scheme_reads_its_loads_at_the_grids_own_times(monkeypatch, scheme):
    """A staircase switching exactly at a grid time must switch at that step for every scheme:
    the loads are read at the grid's times t_{n+1}, not at t_n + Δt (on a linspace grid the
    two differ by an ulp, on either side of the switch)."""
    import warnings

    from hydrolab.problem import layer
    from hydrolab.solve import integrate
    from hydrolab.solve.stepping import Operators
    times = np.linspace(0.0, 70.0, 71) * 0.1
    seen = []
    loads = Operators.loads
    monkeypatch.setattr(Operators, "loads", lambda self, t: seen.append(t) or loads(self, t))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        list(integrate(layer(c_b=10.0, n_el=4), times, scheme))
    assert set(seen) <= set(times)


@pytest.mark.parametrize("name", ["t3", "t6", "q4", "q9"])
def test_the_ion_content_of_a_body_of_revolution_uses_the_assemblys_rule(monkeypatch, name):
    """Triangles have different rules for degrees 2p and 2p + 1: the content integral must use
    the one the axisymmetric assembly uses (its docstring says so), and then its total equals
    the assembled content row's, Σ [c0β Mᵀ, X] y, to round-off."""
    import hydrolab.fem.geometry as fem_geometry
    import hydrolab.post.conserved as conserved
    import hydrolab.problem.forms as system_module
    from hydrolab.mesh import rectangle
    from hydrolab.problem import Dirichlet
    from hydrolab.problem.system import assemble_system
    from hydrolab.solve.stepping import Operators
    problem = Problem(rectangle(1e-3, 1e-3, 3, 3, name), get(name), Material(),
                      dirichlet=(Dirichlet("ux", "left", 0.0), Dirichlet("uy", "bottom", 0.0),
                                 Dirichlet("c", "top", 1.0)),
                      plane="axisymmetric")
    degrees = {}
    for module, key in ((system_module, "assembly"), (conserved, "content")):
        real = module.geometry
        def spy(el, coords, degree=None, *args, _key=key, _real=real, **kw):
            degrees.setdefault(_key, degree)
            return _real(el, coords, degree, *args, **kw)
        monkeypatch.setattr(module, "geometry", spy)
    system = assemble_system(problem)
    rng = np.random.default_rng(0)
    u, c = rng.standard_normal(system.n_u) * 1e-6, rng.standard_normal(system.n_c)
    content = conserved.ion_content(problem, u.reshape(system.u_shape), c)
    row = Operators(system).capacity @ np.concatenate([u, c])      # (assembles the terms)
    assert degrees["content"] == degrees["assembly"] == fem_geometry.rule_degree(get(name), "matrices", True)
    assert abs(content - row.sum()) <= 1e-12 * np.abs(row).sum()


def test_strain_and_stress_of_a_body_of_revolution_hold_the_hoop_component():
    """Uniform swelling of a cylinder, u = e (r, z): every strain is e, the hoop strain u_r/r
    too (also on the axis, where it is the limit ∂u_r/∂r), and with c = −3K e/(χRT) the total
    stress vanishes in all four components (before, stress() failed on a shape error)."""
    from hydrolab.mesh import rectangle
    from hydrolab.post.fields import strain, stress
    from hydrolab.problem import Dirichlet
    problem = Problem(rectangle(1e-3, 2e-3, 3, 4, "q9"), get("q9"), Material(),
                      dirichlet=(Dirichlet("ux", "left", 0.0), Dirichlet("uy", "bottom", 0.0)),
                      plane="axisymmetric")
    e, m = 1e-3, problem.material
    u = e * problem.mesh.nodes
    points = np.array([[0.0, 0.5e-3], [0.3e-3, 1.1e-3], [0.9e-3, 1.9e-3]])
    eps = strain(problem, u, points)
    assert eps.shape == (3, 4)
    assert np.allclose(eps, [[e, e, 0.0, e]] * 3, rtol=1e-12, atol=1e-15)
    _, beta, _ = problem.case.factors(m)
    c = np.full(problem.mesh.n_nodes, -3 * m.bulk * e / (m.chi * m.RT * beta))
    sigma = stress(problem, u, c, points)
    assert sigma.shape == (3, 4) and np.abs(sigma).max() <= 1e-12 * 3 * m.bulk * e
