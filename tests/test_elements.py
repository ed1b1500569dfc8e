"""Element invariants, per element type."""
import numpy as np
import pytest

from hydrolab.elements.line import ELEMENTS
from hydrolab.quadrature import gauss_line

H = np.array([0.3, 1.0, 2.5e-4])
EPS = np.finfo(float).eps


@pytest.fixture(params=sorted(ELEMENTS))
def el(request):
    return ELEMENTS[request.param]


def ref_nodes(el):
    return np.array([-1.0, 1.0] if el.order == 1 else [-1.0, 1.0, 0.0])


def test_shape_functions_are_nodal_and_a_partition_of_unity(el):
    assert np.allclose(el.shape(ref_nodes(el)), np.eye(el.nen), atol=1e-15)
    xi = np.linspace(-1, 1, 7)
    assert np.allclose(el.shape(xi).sum(axis=1), 1.0, atol=1e-15)
    assert np.allclose(el.dshape(xi).sum(axis=1), 0.0, atol=1e-15)


def test_symmetry_and_definiteness(el):
    k, m = el.stiffness(H), el.mass(H)
    assert np.allclose(k, k.transpose(0, 2, 1), rtol=0, atol=1e-15 / H.min())
    assert np.allclose(m, m.transpose(0, 2, 1), rtol=0, atol=1e-15 * H.max())
    kev, mev = np.linalg.eigvalsh(k), np.linalg.eigvalsh(m)
    assert np.all(mev > 0)                                   # capacity X: positive definite
    # stiffness: one zero eigenvalue (constants), the others positive
    assert np.all(np.abs(kev[:, 0]) < 100 * EPS * kev[:, -1])
    assert np.all(kev[:, 1:] > 0)


def test_null_spaces(el):
    ones = np.ones(el.nen)
    x_local = (ref_nodes(el)[None, :] + 1) * H[:, None] / 2      # nodal x in each element
    k, m, g = el.stiffness(H), el.mass(H), el.coupling(H)
    assert np.allclose(k @ ones, 0, atol=100 * EPS / H.min())   # constants cost nothing
    # a rigid translation gives no volume strain: Mᵀ·1 = 0
    assert np.allclose(np.einsum("eij,i->ej", g, ones), 0, atol=100 * EPS)
    # u = x gives ε_v = 1: Mᵀ x = ∫ N dx = row sums of the mass matrix
    assert np.allclose(np.einsum("eij,ei->ej", g, x_local), m.sum(axis=2), rtol=1e-13)


def test_kernels_agree_with_gauss_quadrature(el):
    xi, w = gauss_line(el.order + 1)           # exact for the degree-2p integrands
    n, dn = el.shape(xi), el.dshape(xi)
    for h in H:
        dx = dn * 2 / h
        jac = h / 2
        assert np.allclose(el.stiffness(h), np.einsum("q,qi,qj->ij", w * jac, dx, dx), rtol=1e-14)
        assert np.allclose(el.mass(h), np.einsum("q,qi,qj->ij", w * jac, n, n), rtol=1e-14)
        assert np.allclose(el.coupling(h), np.einsum("q,qi,qj->ij", w * jac, dx, n), rtol=1e-14,
                           atol=1e-15)
