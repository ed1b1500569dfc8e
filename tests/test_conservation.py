"""A closed layer keeps its ion content; the swelling convention dissipates its energy."""
import numpy as np
import pytest

from hydrolab import Material
from hydrolab.problem import Dirichlet, Piecewise, Traction
from hydrolab.fem.elements import get
from hydrolab.mesh import line
from hydrolab.post import energy, ion_content
from hydrolab.problem import Problem
from hydrolab.problem import assemble_system
from hydrolab.solve import integrate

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
    content = [ion_content(p, s.u, s.c)
               for _, s in integrate(p, steps(p), scheme, capacity=capacity)]
    content = np.array(content)
    assert content.size == 1001
    # exact in exact arithmetic; each backward-stable solve leaves a residual of at most
    # ~ n ε of the content in the summed conservation rows, and 1000 such add up (they can
    # share a sign: the same factor, similar right-hand sides): 1000 n ε, n the unknowns
    n = 2 * p.mesh.n_nodes
    assert np.max(np.abs(content - content[0])) <= 1000 * n * np.finfo(float).eps * abs(content[0])


@pytest.mark.parametrize("capacity", ["consistent", "lumped"])
@pytest.mark.parametrize("scheme", ["backward-euler", "crank-nicolson"])
def test_discrete_energy_never_increases(scheme, capacity):
    p = closed_layer("line2", "swelling")
    system = assemble_system(p, capacity)
    e = np.array([energy(system, s.u, s.c) for _, s in integrate(p, steps(p), scheme,
                                                                  capacity=capacity)])
    assert np.all(np.diff(e) <= 1e-12 * e[0])      # never increases (to round-off) ...
    assert e[-1] < 0.9 * e[0]                        # ... and the diffusion does dissipate


def loaded_layer(element, convention, traction):
    """A layer closed to ions (no flux, no prescribed c anywhere) under a time-varying total
    traction: the load squeezes volume, so ions and volume strain exchange (∫c and ∫ε each
    change) while their sum ∫(c + c0 ε) must not."""
    el = get(element)
    return Problem(line(L, 12, el.order), el, Material(convention=convention),
                   dirichlet=(Dirichlet("u", "left", 0.0),),
                   tractions=(Traction("right", traction),),
                   initial_c=Piecewise(breaks=(0.5 * L,), values=(5.0, 0.0)))


GRIDS = {"uniform": lambda t_end: np.linspace(0.0, t_end, 81),
         "geometric": lambda t_end: np.concatenate([[0.0], np.geomspace(1e-3 * t_end, t_end, 60)])}
LOADED = [("line2", "backward-euler", "consistent", "uniform"),
          ("line2", "crank-nicolson", "lumped", "uniform"),
          ("line2", "bdf2", "lumped", "geometric"),
          ("line3", "backward-euler", "consistent", "geometric"),
          ("line3", "crank-nicolson", "consistent", "geometric"),
          ("line3", "bdf2", "consistent", "uniform"),
          ("line3", "bdf2", "consistent", "geometric")]


@pytest.mark.filterwarnings("ignore::hydrolab.solve.bounds.MonotonicityWarning")
@pytest.mark.parametrize("element, scheme, capacity, grid", LOADED)
@pytest.mark.parametrize("convention", ["swelling", "printed"])
def test_loaded_closed_layer_exchanges_ions_and_volume_but_conserves_their_sum(
        convention, element, scheme, capacity, grid):
    from hydrolab.problem import table
    p0 = loaded_layer(element, convention, 0.0)
    t_end = 0.5 * L**2 / p0.material.effective_diffusivity()
    load = table([0.0, 0.3 * t_end, t_end], [0.0, -2e4, 5e3])     # squeeze, then pull
    p = loaded_layer(element, convention, load)
    ions, volume = [], []
    c0 = p.material.c0
    for _, s in integrate(p, GRIDS[grid](t_end), scheme, capacity=capacity):
        ions.append(ion_content(p, 0 * s.u, s.c))          # ∫c
        volume.append(ion_content(p, s.u, 0 * s.c))        # c0 ∫ε
    ions, volume = np.array(ions), np.array(volume)
    total = ions + volume
    # the coupling is active: each part changes by more than a tenth of the total ...
    assert np.ptp(ions) > 0.1 * abs(total[0]) and np.ptp(volume) > 0.1 * abs(total[0])
    # ... and the sum is conserved to round-off: ~eps (1 + Δt D/h²) a step, Δt D/h² ≲ 10 here
    assert np.max(np.abs(total - total[0])) <= 1e-11 * abs(total[0])
