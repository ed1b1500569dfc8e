"""2D element invariants and agreement of the numeric kernels with sympy's exact integrals."""
import numpy as np
import pytest
import sympy as sp

from hydrolab.derive import plane as dp
from hydrolab.fem import geometry as pm, kernels as pk
from hydrolab.fem.elements import CELLS, ELEMENTS

EPS = np.finfo(float).eps
RNG = np.random.default_rng(7)


@pytest.fixture(params=CELLS[2])
def el(request):
    return ELEMENTS[request.param]


def ref_points(el, n=5):
    p = RNG.uniform(0, 1, (n, 2))
    if el.reference == "quad":
        return 2 * p - 1
    return np.column_stack([p[:, 0] * (1 - p[:, 1]), p[:, 1]])


def test_generated_shape_functions_equal_sympy(el):
    pts = ref_points(el)
    funcs = dp.shape_functions(el.name)
    n_sym = sp.lambdify((dp.xi, dp.eta), funcs)
    d_sym = sp.lambdify((dp.xi, dp.eta), [[sp.diff(f, v) for v in (dp.xi, dp.eta)] for f in funcs])
    for (a, b), n_num, d_num in zip(pts, el.shape(pts), el.dshape(pts)):
        assert np.allclose(n_num, n_sym(a, b), rtol=0, atol=1e-14)
        assert np.allclose(d_num, np.array(d_sym(a, b), dtype=float), rtol=0, atol=1e-14)


def test_nodal_and_partition_of_unity(el):
    nodes = np.array(dp.NODES[el.name], dtype=float)
    assert np.allclose(el.shape(nodes), np.eye(el.nen), atol=1e-15)
    pts = ref_points(el)
    assert np.allclose(el.shape(pts).sum(axis=1), 1, atol=1e-15)
    assert np.allclose(el.dshape(pts).sum(axis=1), 0, atol=1e-14)


def physical_cell(el, a=1.5, b=1.0):
    """One affine cell: the a × b rectangle (quads) or the right triangle with legs a, b."""
    ref = np.array(dp.NODES[el.name], dtype=float)
    if el.reference == "quad":
        return np.column_stack([(ref[:, 0] + 1) * a / 2, (ref[:, 1] + 1) * b / 2])[None]
    return np.column_stack([ref[:, 0] * a, ref[:, 1] * b])[None]


def test_numeric_kernels_equal_exact_integrals(el):
    lam, mu = sp.Rational(3, 10), sp.Rational(1, 2)
    c_sym = sp.Matrix([[lam + 2 * mu, lam, 0], [lam, lam + 2 * mu, 0], [0, 0, mu]])
    exact = {k: np.array(v, dtype=float)
             for k, v in dp.cell_integrals(el.name, sp.Rational(3, 2), 1, c_sym).items()}
    geo = pm.geometry(el, physical_cell(el))
    c = np.array([[1.3, 0.3, 0], [0.3, 1.3, 0], [0, 0, 0.5]])
    numeric = {"stiffness": pk.diffusion(geo)[0], "mass": pk.mass(geo)[0],
               "coupling": pk.coupling(geo, (1.0, 1.0, 0.0))[0], "elastic": pk.elastic(geo, c)[0]}
    for name, value in numeric.items():
        assert np.allclose(value, exact[name], rtol=1e-12, atol=1e-13 * np.abs(exact[name]).max())


def test_symmetry_definiteness_null_spaces(el):
    coords = physical_cell(el) + RNG.uniform(-0.05, 0.05, physical_cell(el).shape)
    geo = pm.geometry(el, coords)
    c = np.array([[1.3, 0.3, 0], [0.3, 1.3, 0], [0, 0, 0.5]])
    k_s, k_c, x, m = pk.elastic(geo, c)[0], pk.diffusion(geo)[0], pk.mass(geo)[0], pk.coupling(geo, (1.0, 1.0, 0.0))[0]
    for a in (k_s, k_c, x):
        assert np.allclose(a, a.T, rtol=0, atol=1e3 * EPS * np.abs(a).max())
    ev_s, ev_c = np.linalg.eigvalsh(k_s), np.linalg.eigvalsh(k_c)
    tol = 1e3 * EPS
    assert np.sum(np.abs(ev_s) < tol * ev_s.max()) == 3 and np.all(ev_s > -tol * ev_s.max())
    assert np.sum(np.abs(ev_c) < tol * ev_c.max()) == 1 and np.all(ev_c > -tol * ev_c.max())
    assert np.all(np.linalg.eigvalsh(x) > 0)
    xy = coords[0]
    rigid = [np.tile([1.0, 0.0], el.nen), np.tile([0.0, 1.0], el.nen),
             np.column_stack([-xy[:, 1], xy[:, 0]]).ravel()]
    for r in rigid:
        assert np.allclose(k_s @ r, 0, atol=tol * np.abs(k_s).max())
        assert np.allclose(r @ m, 0, atol=tol * np.abs(m).max())     # no volume change
    assert np.allclose(k_c @ np.ones(el.nen), 0, atol=tol * np.abs(k_c).max())
    # u = x gives ∇·u = 1: Mᵀ u = ∫ N dA = row sums of X
    assert np.allclose(np.column_stack([xy[:, 0], 0 * xy[:, 0]]).ravel() @ m, x.sum(axis=1),
                       rtol=1e-12)


def test_inverted_cell_is_refused(el):
    coords = physical_cell(el)[:, ::-1] if el.reference == "quad" else physical_cell(el)[..., ::-1]
    with pytest.raises(ValueError, match="Jacobian"):
        pm.geometry(el, coords)
