"""Exact reproduction: a solution in the discrete space, linear in time, reproduced to round-off.

c = α t + b x and σ(t) = −α (λ+2μ) S t / c0 solve (19)-(20) in the layer: D c'' = 0 and
ċ + c0 ε̇ = 0 with ε = (σ − χRTc)/(λ+2μ).  Then u = (σ x − χRT(α t x + b x²/2))/(λ+2μ) is
quadratic in x, so quadratic elements hold it exactly (linear ones when b = 0), and every
scheme integrates fields linear in t exactly.
"""
import numpy as np
import pytest

from hydrolab import Material
from hydrolab.problem import Dirichlet, Flux, Traction, table
from hydrolab.fem.elements import get
from hydrolab.mesh import line
from hydrolab.problem import Problem
from hydrolab.solve import integrate

L, ALPHA, T_END = 1e-3, 1e-3, 2e3


def exact_problem(element, convention, b):
    m = Material(convention=convention)
    mod = m.oedometric
    rate = -ALPHA * mod * m.storage(mod) / m.c0           # σ̇ (Pa/s)
    el = get(element)
    times = [0.0, T_END]
    p = Problem(line(L, 6, el.order), el, m,
                dirichlet=(Dirichlet("u", "left", 0.0),
                           Dirichlet("c", "right", table(times, [b * L, ALPHA * T_END + b * L]))),
                tractions=(Traction("right", table(times, [0.0, rate * T_END])),),
                fluxes=(Flux("left", m.D * b),),             # q̄ = −D c'·n with n = −1
                initial_c=lambda x: b * x)

    def exact(x, t):
        sigma = rate * t
        c = ALPHA * t + b * x
        u = (sigma * x - m.chi * m.RT * (ALPHA * t * x + b * x**2 / 2)) / mod
        return u, c
    return p, exact


@pytest.mark.parametrize("scheme", ["backward-euler", "crank-nicolson", "bdf2", "tr-bdf2"])
@pytest.mark.parametrize("convention", ["swelling", "printed"])
@pytest.mark.parametrize("element, b", [("line3", 2e4), ("line2", 0.0)])
def test_reproduced_to_round_off(element, b, convention, scheme):
    p, exact = exact_problem(element, convention, b)
    times = np.concatenate([np.linspace(0, 0.3 * T_END, 4), np.linspace(0.4, 1, 4) * T_END])
    x = p.mesh.nodes[:, 0]
    for t, s in integrate(p, times, scheme):
        u, c = exact(x, t)
        # round-off: a few hundred ulps of the largest value, over ~10 solves of a small system
        assert np.max(np.abs(s.c - c)) <= 1e3 * np.finfo(float).eps * np.max(np.abs(c))
        assert np.max(np.abs(s.u - u)) <= 1e3 * np.finfo(float).eps * np.max(np.abs(u))
