"""2D reference elements (Q4, Q8, Q9, T3, T6) and plane-strain/plane-stress elasticity, with sympy.

Quadrilaterals live on ξ, η ∈ [−1, 1]², triangles on {ξ, η ≥ 0, ξ + η ≤ 1}.  Node orders are
those of gmsh and VTK (corners counter-clockwise, then edge midpoints, then the centre), so
meshes read through meshio need no reordering.

The element matrices of Eqs. (33)-(34) are integrals over the physical element of
products of N, ∇N and the elasticity matrix C; :func:`cell_integrals` gives them in
closed form on an affine cell (the tests compare the numeric kernels with it).
"""
from __future__ import annotations

import sympy as sp

from ..errors import InputError
from ..fem.elements import CELLS, ELEMENTS

xi, eta = sp.symbols("xi eta", real=True)
E, nu = sp.symbols("E nu", positive=True)

#: reference node coordinates, reference shape, edges and polynomial space of each 2D
#: element, read from the element's own file (``hydrolab/fem/elements/<name>.py``)
NODES = {name: [tuple(sp.nsimplify(v) for v in p) for p in ELEMENTS[name].nodes]
         for name in CELLS[2]}
SHAPES = {name: ELEMENTS[name].reference for name in CELLS[2]}
EDGES = {name: list(ELEMENTS[name].facets) for name in CELLS[2]}
MONOMIALS = {name: list(ELEMENTS[name].monomials) for name in CELLS[2]}


def shape_functions(name: str) -> list[sp.Expr]:
    """N_a(ξ, η), a = 0..nen-1, in the node order of :data:`NODES`: the basis of the element's
    polynomial space (its ``monomials`` ξ^i η^j) that is 1 at node a and 0 at the others,
    N = mᵀ V⁻¹ with V_ab = m_b(node a) (the Vandermonde matrix of the nodes; Ciarlet, *The
    Finite Element Method for Elliptic Problems*, 1978, §2.2).  One rule for every element:
    tensor-product Lagrange (Q4, Q9), serendipity (Q8) and triangles (T3, T6) differ only in
    their nodes and monomials."""
    mono = [xi**i * eta**j for i, j in MONOMIALS[name]]
    nodes = NODES[name]
    if len(mono) != len(nodes):
        raise InputError(f"monomials of {name!r}: {len(mono)} is out of range: allowed one per "
                         f"node ({len(nodes)})")
    vander = sp.Matrix([[m.subs({xi: a, eta: b}) for m in mono] for a, b in nodes])
    coeffs = vander.inv()                                # column a: the coefficients of N_a
    return [sp.expand(sum(coeffs[k, a] * mono[k] for k in range(len(mono))))
            for a in range(len(nodes))]


def elasticity_matrix(plane: str = "strain") -> sp.Matrix:
    """Voigt matrix C (σ_xx, σ_yy, σ_xy) = C (ε_xx, ε_yy, 2ε_xy) in E, ν.

    Plane stress is σ_zz = 0 with the in-plane law condensed; see ``05_fe_2d``.
    """
    lam = E * nu / ((1 + nu) * (1 - 2 * nu))
    mu = E / (2 * (1 + nu))
    if plane == "stress":
        lam = sp.simplify(2 * lam * mu / (lam + 2 * mu))
    return sp.Matrix([[lam + 2 * mu, lam, 0], [lam, lam + 2 * mu, 0], [0, 0, mu]]).applyfunc(sp.simplify)


def rectangle_integrals(name: str, a, b, plane: str = "strain") -> dict[str, sp.Matrix]:
    """Exact element integrals on the rectangle [0, a] × [0, b] (quadrilaterals), with the
    elasticity matrix of ``plane`` in symbols E, ν; see :func:`cell_integrals`."""
    return cell_integrals(name, a, b, elasticity_matrix(plane))


def reference_integral(expr: sp.Expr, shape: str) -> sp.Expr:
    """Exact integral of a polynomial in ξ, η over the reference element, term by term:
    ∫∫ ξ^i η^j = (2/(i+1))(2/(j+1)) for even i, j (else 0) on [−1, 1]², and i! j!/(i+j+2)!
    on the triangle (the Dirichlet integral; Stroud, *Approximate Calculation of Multiple
    Integrals*, 1971, §2.7)."""
    total = sp.Integer(0)
    for (i, j), coeff in sp.Poly(sp.expand(expr), xi, eta).terms():
        if shape == "quad":
            if i % 2 == 0 and j % 2 == 0:
                total += coeff * sp.Rational(2, i + 1) * sp.Rational(2, j + 1)
        else:
            total += coeff * sp.factorial(i) * sp.factorial(j) / sp.factorial(i + j + 2)
    return total


def cell_integrals(name: str, a, b, c_voigt: sp.Matrix) -> dict[str, sp.Matrix]:
    """Exact element integrals on an affine cell: the rectangle [0, a] × [0, b] for
    quadrilaterals, the right triangle with legs a (along x) and b (along y) for triangles.

    Keys: ``stiffness`` ∫ ∇N·∇N (for K_c/D), ``mass`` ∫ N Nᵀ (X), ``coupling`` ∫ B_vᵀ N (M,
    rows interleaved u_x, u_y per node), ``elastic`` ∫ B_uᵀ C B_u (K_s).
    """
    n = sp.Matrix(shape_functions(name))
    if SHAPES[name] == "quad":
        jac, sx, sy = a * b / 4, 2 / a, 2 / b
    else:
        jac, sx, sy = a * b, 1 / a, 1 / b
    dx, dy = n.diff(xi) * sx, n.diff(eta) * sy
    nen = len(n)
    b_v = sp.Matrix(1, 2 * nen, lambda _, k: dx[k // 2] if k % 2 == 0 else dy[k // 2])
    b_u = sp.zeros(3, 2 * nen)
    for k in range(nen):
        b_u[0, 2 * k], b_u[1, 2 * k + 1] = dx[k], dy[k]
        b_u[2, 2 * k], b_u[2, 2 * k + 1] = dy[k], dx[k]
    integ = lambda m: m.applyfunc(lambda e: sp.cancel(jac * reference_integral(e, SHAPES[name])))
    return {"stiffness": integ(dx * dx.T + dy * dy.T), "mass": integ(n * n.T),
            "coupling": integ(b_v.T * n.T), "elastic": integ(b_u.T * c_voigt * b_u)}
