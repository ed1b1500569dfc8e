"""The literal Eq. (38): as printed it fails; the corrected scheme passes the same case."""
import numpy as np

from hydrolab import Material, analytic
from hydrolab.boundary import step
from hydrolab.problem import layer
from hydrolab.system import assemble_system
from hydrolab.timestepping import integrate

L, C_B = 1e-3, 10.0
M = Material()
SCALE = L**2 / M.effective_diffusivity()
TIMES = np.linspace(0.0, 0.1 * SCALE, 41)


def test_printed_38_blows_up_where_the_corrected_scheme_converges():
    p = layer(M, L, 16, c_b=C_B)
    printed = [np.abs(s.c).max() for _, s in integrate(p, TIMES, "paper-printed", theta=0.5)]
    # the exact c stays within [0, c_b]; the printed scheme grows without bound
    assert printed[-1] > 1e6 * C_B
    assert all(b > a for a, b in zip(printed[1:-1], printed[2:]))     # monotone growth
    *_, (t, s) = integrate(p, TIMES, "crank-nicolson")
    exact, _ = analytic.concentration_load(p.mesh.nodes[:, 0], [t], M, L, C_B)
    assert np.max(np.abs(s.c - exact[:, 0])) < 0.01 * C_B


def equilibrium_residuals(scheme):
    p = layer(M, L, 16, c_b=0.0, traction=step(-1e4))
    sysm = assemble_system(p)
    free = np.arange(1, p.mesh.n_nodes)
    out = []
    for t, s in integrate(p, TIMES, scheme, theta=0.5):
        f_s, _ = sysm.loads(t)
        r = sysm.K_s @ s.u + sysm.coupling * (sysm.M @ s.c) - f_s
        out.append(np.abs(r[free]).max())
    return np.array(out[1:])


def test_theta_on_the_equilibrium_row_never_recovers_from_a_sudden_load():
    # θ = 1/2 on (31): r_{n+1} = −r_n, so the first step's residual (the whole load) persists
    paper = equilibrium_residuals("paper-corrected")
    assert np.all(paper > 0.5 * 1e4)
    ours = equilibrium_residuals("crank-nicolson")
    assert np.all(ours < 1e-9 * 1e4)
