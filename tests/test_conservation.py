"""A closed layer keeps its ion content; the swelling convention dissipates its energy."""
import numpy as np
import pytest

from hydrolab import Material
from hydrolab.boundary import Dirichlet, Piecewise, Traction
from hydrolab.elements.line import get
from hydrolab.mesh import line
from hydrolab.post import energy, ion_content
from hydrolab.problem import Problem
from hydrolab.system import assemble_system
from hydrolab.timestepping import integrate

L = 1e-3


def closed_layer(element="line2", convention="swelling"):
    el = get(element)
    m = Material(convention=convention)
    return Problem(line(L, 20, el.order), el, m, dirichlet=(Dirichlet("u", "left", 0.0),),
                   tractions=(Traction("right", 0.0),),
                   initial_c=Piecewise(breaks=(0.6 * L,), values=(0.0, 20.0)))


def steps(p, n=1000):
    scale = L**2 / p.material.effective_diffusivity()
    return np.linspace(0.0, 0.5 * scale, n + 1)


@pytest.mark.parametrize("capacity", ["consistent", "lumped"])
@pytest.mark.parametrize("scheme", ["backward-euler", "crank-nicolson", "bdf2"])
@pytest.mark.parametrize("element", ["line2", "line3"])
@pytest.mark.parametrize("convention", ["swelling", "printed"])
def test_ion_content_constant_over_1000_steps(element, scheme, capacity, convention):
    p = closed_layer(element, convention)
    content = [ion_content(p.mesh, p.element, s.u, s.c, p.material.c0)
               for _, s in integrate(p, steps(p), scheme, capacity=capacity)]
    content = np.array(content)
    assert content.size == 1001
    assert np.max(np.abs(content - content[0])) <= 1e-12 * abs(content[0])


@pytest.mark.parametrize("capacity", ["consistent", "lumped"])
@pytest.mark.parametrize("scheme", ["backward-euler", "crank-nicolson"])
def test_discrete_energy_never_increases(scheme, capacity):
    p = closed_layer("line2", "swelling")
    system = assemble_system(p, capacity)
    e = np.array([energy(system, s.u, s.c) for _, s in integrate(p, steps(p), scheme,
                                                                  capacity=capacity)])
    assert np.all(np.diff(e) <= 1e-12 * e[0])      # never increases (to round-off) ...
    assert e[-1] < 0.9 * e[0]                        # ... and the diffusion does dissipate
