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


def polys(exprs) -> list[sp.Poly]:
    """Polynomials in ξ, η (sympy's ``Poly``: products expand as they are made, in the
    coefficients' own domain, far faster than expanding products of expressions)."""
    return [sp.Poly(e, xi, eta) for e in exprs]


def reference_integral(expr, shape: str) -> sp.Expr:
    """Exact integral of a polynomial in ξ, η (an expression or a ``Poly``) over the reference
    element, term by term: ∫∫ ξ^i η^j = (2/(i+1))(2/(j+1)) for even i, j (else 0) on
    [−1, 1]², and i! j!/(i+j+2)! on the triangle (the Dirichlet integral; Stroud,
    *Approximate Calculation of Multiple Integrals*, 1971, §2.7)."""
    total = sp.Integer(0)
    poly = expr if isinstance(expr, sp.Poly) else sp.Poly(sp.expand(expr), xi, eta)
    for (i, j), coeff in poly.terms():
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
    n = polys(shape_functions(name))
    if SHAPES[name] == "quad":
        jac, sx, sy = a * b / 4, 2 / a, 2 / b
    else:
        jac, sx, sy = a * b, 1 / a, 1 / b
    dx, dy = [f.diff(xi) * sx for f in n], [f.diff(eta) * sy for f in n]
    b_v = [g for pair in zip(dx, dy) for g in pair]                 # (u_x, u_y) per node
    b_u = strain_rows(dx, dy, 3)
    c_b = product(c_voigt, b_u)
    integ = lambda rows, cols, f: sp.Matrix(rows, cols, lambda r, s: sp.cancel(
        jac * reference_integral(f(r, s), SHAPES[name])))
    m = len(b_v)
    return {"stiffness": integ(len(n), len(n), lambda r, s: dx[r] * dx[s] + dy[r] * dy[s]),
            "mass": integ(len(n), len(n), lambda r, s: n[r] * n[s]),
            "coupling": integ(m, len(n), lambda r, s: b_v[r] * n[s]),
            "elastic": integ(m, m, lambda r, s: dot(b_u, c_b, r, s))}


def strain_rows(dx: list, dy: list, n_rows: int) -> list[list]:
    """The rows (ε_xx, ε_yy, 2ε_xy, then zero rows up to ``n_rows``) of B_u as lists of
    polynomials, u dofs interleaved (u_x, u_y) per node."""
    zero = sp.Poly(0, xi, eta)
    rows = [[zero] * (2 * len(dx)) for _ in range(n_rows)]
    for k, (gx, gy) in enumerate(zip(dx, dy)):
        rows[0][2 * k], rows[1][2 * k + 1] = gx, gy
        rows[2][2 * k], rows[2][2 * k + 1] = gy, gx
    return rows


def product(c: sp.Matrix, rows: list[list]) -> list[list]:
    """The rows of C·B for polynomial rows B (lists of ``Poly``)."""
    zero = sp.Poly(0, xi, eta)
    return [[sum((rows[j][k] * c[i, j] for j in range(len(rows)) if c[i, j] != 0), zero)
             for k in range(len(rows[0]))] for i in range(c.shape[0])]


def dot(left: list[list], right: list[list], r: int, s: int):
    """Σ_i left[i][r] · right[i][s]: entry (r, s) of leftᵀ right."""
    return sum((left[i][r] * right[i][s] for i in range(len(left))), sp.Poly(0, xi, eta))
