"""1D Lagrange elements on ξ ∈ [−1, 1] and their element integrals, derived with sympy.

An element of length h maps x = x_a + (1 + ξ) h/2, so dx = h/2 dξ and d/dx = (2/h) d/dξ.
With N the shape functions (the same for u and c, equal-order interpolation), the element
integrals of Eqs. (33)-(34) in 1D are

* stiffness  ∫ N_x N_xᵀ dx  (times λ+2μ gives K_s, times D gives K_c),
* mass       ∫ N Nᵀ dx       (the capacity X),
* coupling   ∫ N_x Nᵀ dx     (the mass-transport matrix M, B_v = N_x in 1D).
"""
from __future__ import annotations

import sympy as sp

xi, h = sp.symbols("xi h", real=True)

from ..fem.elements import CELLS, ELEMENTS

#: reference node coordinates of each element, in local node order (read from the
#: element's own file)
NODES = {name: [sp.nsimplify(p[0]) for p in ELEMENTS[name].nodes] for name in CELLS[1]}


def shape_functions(name: str) -> list[sp.Expr]:
    """Lagrange polynomials through the element's reference nodes."""
    nodes = NODES[name]
    out = []
    for i, xi_i in enumerate(nodes):
        expr = sp.Integer(1)
        for j, xi_j in enumerate(nodes):
            if j != i:
                expr *= (xi - xi_j) / (xi_i - xi_j)
        out.append(sp.expand(expr))
    return out


def element_integrals(name: str) -> dict[str, sp.Matrix]:
    """Exact element integrals as functions of the element length h (sympy matrices)."""
    n = sp.Matrix(shape_functions(name))
    n_x = n.diff(xi) * 2 / h
    jac = h / 2
    integrate = lambda m: m.applyfunc(lambda e: sp.simplify(sp.integrate(e * jac, (xi, -1, 1))))
    return {
        "stiffness": integrate(n_x * n_x.T),
        "mass": integrate(n * n.T),
        "coupling": integrate(n_x * n.T),
    }
