"""1D element invariants, and the quadrature kernels against sympy's closed forms."""
import numpy as np
import pytest

from hydrolab.derive import line as dl
from hydrolab.fem import kernels as pk
from hydrolab.fem.elements import ELEMENTS
from hydrolab.fem.elements import generated_line as gen
from hydrolab.fem.geometry import geometry

H = np.array([0.3, 1.0, 2.5e-4])
EPS = np.finfo(float).eps


@pytest.fixture(params=["line2", "line3"])
def el(request):
    return ELEMENTS[request.param]


def ref_nodes(el):
    return np.array(el.nodes)


def cells(el):
    """One cell [0, h] per h of H, (n_el, nen, 1)."""
    return (ref_nodes(el)[None, :, :] + 1) * H[:, None, None] / 2


def matrices(el):
    geo = geometry(el, cells(el))
    return pk.diffusion(geo), pk.mass(geo), pk.coupling(geo, (1.0,))


def test_shape_functions_are_nodal_and_a_partition_of_unity(el):
    assert np.allclose(el.shape(ref_nodes(el)), np.eye(el.nen), atol=1e-15)
    xi = np.linspace(-1, 1, 7)[:, None]
    assert np.allclose(el.shape(xi).sum(axis=1), 1.0, atol=1e-15)
    assert np.allclose(el.dshape(xi).sum(axis=1), 0.0, atol=1e-15)


def test_symmetry_and_definiteness(el):
    k, m, _ = matrices(el)
    assert np.allclose(k, k.transpose(0, 2, 1), rtol=0, atol=1e-15 / H.min())
    assert np.allclose(m, m.transpose(0, 2, 1), rtol=0, atol=1e-15 * H.max())
    kev, mev = np.linalg.eigvalsh(k), np.linalg.eigvalsh(m)
    assert np.all(mev > 0)                                   # capacity X: positive definite
    # stiffness: one zero eigenvalue (constants), the others positive
    assert np.all(np.abs(kev[:, 0]) < 100 * EPS * kev[:, -1])
    assert np.all(kev[:, 1:] > 0)


def test_null_spaces(el):
    ones = np.ones(el.nen)
    x_local = cells(el)[..., 0]                               # nodal x in each element
    k, m, g = matrices(el)
    assert np.allclose(k @ ones, 0, atol=100 * EPS / H.min())   # constants cost nothing
    # a rigid translation gives no volume strain: Mᵀ·1 = 0
    assert np.allclose(np.einsum("eij,i->ej", g, ones), 0, atol=100 * EPS)
    # u = x gives ε_v = 1: Mᵀ x = ∫ N dx = row sums of the mass matrix
    assert np.allclose(np.einsum("eij,ei->ej", g, x_local), m.sum(axis=2), rtol=1e-13)


def test_quadrature_kernels_equal_the_sympy_closed_forms(el):
    """The numeric code integrates sympy's shape functions by Gauss quadrature; the
    generated closed forms (``hydrolab/derive/line.py``) must agree to round-off, and the
    generated file must be sympy's result evaluated (checked at h = 0.3)."""
    k, m, g = matrices(el)
    closed = {"stiffness": k, "mass": m, "coupling": g}
    for kind, value in closed.items():
        assert np.allclose(getattr(gen, f"{el.name}_{kind}")(H), value, rtol=1e-13, atol=1e-15 / H.min())
    exact = dl.element_integrals(el.name)
    for kind, mat in exact.items():
        ref = np.array(mat.subs(dl.h, 0.3).evalf(), dtype=float)
        assert np.allclose(getattr(gen, f"{el.name}_{kind}")(np.array([0.3]))[0], ref, rtol=1e-14)


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_the_jacobians_determinants_and_inverses_are_lapacks(dim):
    """Cramer's rule (dim ≤ 2) and LAPACK (dim 3) against NumPy's determinant and inverse,
    and the gradients' products against the contraction they stand for, to round-off."""
    from hydrolab.fem.geometry import det_inv, gradients_of, jacobians
    rng = np.random.default_rng(dim)
    coords = rng.uniform(-1.0, 1.0, (7, 5, dim))
    dn = rng.uniform(-1.0, 1.0, (4, 5, dim))
    jac = jacobians(coords, dn)
    assert np.allclose(jac, np.einsum("eai,qak->eqik", coords, dn), rtol=0, atol=1e-14)
    det, inv = det_inv(jac)
    scale = np.abs(jac).max() ** dim
    assert np.abs(det - np.linalg.det(jac)).max() <= 1e-14 * scale
    ok = np.abs(det) > 1e-3 * scale                        # away from singular: inverses compare
    assert np.allclose(inv[ok], np.linalg.inv(jac[ok]), rtol=1e-10, atol=0)
    assert det_inv(jac, inverse=False)[1] is None
    grads = gradients_of(dn, inv)
    assert np.allclose(grads, np.einsum("qak,eqki->eqai", dn, inv), rtol=1e-13, atol=0)


@pytest.mark.parametrize("el", ["q9", "t6", "line3"])
def test_remembered_shape_values_are_the_expressions_values_and_read_only(el):
    """Each point set's values are the generated expressions' (also past the number of point
    sets kept), and cannot be written over by a caller."""
    from hydrolab.fem.elements.element import REMEMBERED
    e = ELEMENTS[el]
    rng = np.random.default_rng(0)
    sets = [rng.uniform(0.0, 0.5, (3, e.dim)) for _ in range(REMEMBERED + 3)]
    first = [e.shape(p).copy() for p in sets]
    for p, want in zip(sets + sets[:2], first + first[:2]):    # the first ones were dropped
        got = e.shape(p)
        assert np.array_equal(got, want) and not got.flags.writeable
        assert np.allclose(got.sum(axis=1), 1.0)              # a partition of unity there
    with pytest.raises(ValueError):
        e.dshape(sets[0])[0, 0, 0] = 1.0
