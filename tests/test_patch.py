"""Patch tests: linear displacement and concentration fields reproduced to round-off on a
distorted mesh, for every element type, with a traction on the total stress (linear along
the loaded edge, whose nodes are unevenly spaced) and the body force the chemical gradient
needs.  The elastic and chemical stresses are written here from E and ν."""
import numpy as np
import pytest

from hydrolab.fem.elements import CELLS, get

from hydrolab import Material
from hydrolab.problem import Dirichlet, Field
from hydrolab.mesh import Mesh
from hydrolab.mesh import compact, rectangle
from hydrolab.problem import Problem, traction
from hydrolab.solve import integrate

GRAD_U = np.array([[2e-3, -1e-3], [5e-4, 3e-3]])      # du_i/dx_j
G_C = np.array([4e3, -2e3])                            # ∇c, mol/m⁴


def distorted(element):
    m = rectangle(2e-3, 1e-3, 4, 3, "q9" if get(element).order == 2 else "q4")
    rng = np.random.default_rng(3)
    vertices = rectangle(2e-3, 1e-3, 4, 3, "q4").nodes
    inner = (vertices[:, 0] > 0) & (vertices[:, 0] < 2e-3) & (vertices[:, 1] > 0) & (vertices[:, 1] < 1e-3)
    moved = vertices + inner[:, None] * rng.uniform(-0.15e-3, 0.15e-3, vertices.shape)
    # the loaded top edge stays straight but its nodes are unevenly spaced, so that a linear
    # traction needs the edge rule's full degree (with even spacing the errors would cancel)
    top = np.isclose(vertices[:, 1], 1e-3) & (vertices[:, 0] > 0) & (vertices[:, 0] < 2e-3)
    moved[top, 0] += rng.uniform(-0.2e-3, 0.2e-3, top.sum())
    if get(element).order == 1:
        mesh = Mesh(moved, m.cells, m.boundaries, m.facets, "q4")
    else:                    # vertices moved, edge and centre nodes at midpoints (straight edges)
        nodes = m.nodes.copy()
        corner_ids = m.cells[:, :4]
        nodes[np.unique(corner_ids)] = moved
        nodes[m.cells[:, 4:8]] = (nodes[m.cells[:, [0, 1, 2, 3]]] + nodes[m.cells[:, [1, 2, 3, 0]]]) / 2
        nodes[m.cells[:, 8]] = nodes[m.cells[:, :4]].mean(axis=1)
        mesh = Mesh(nodes, m.cells, m.boundaries, m.facets, "q9")
    if get(element).split is not None:          # triangles, or q8 (the centres dropped)
        cells = np.concatenate([mesh.cells[:, list(h)] for h in get(element).split[1]])
        mesh = compact(Mesh(mesh.nodes, cells, mesh.boundaries, mesh.facets, element))
    return mesh


@pytest.mark.parametrize("convention", ["swelling", "printed"])
@pytest.mark.parametrize("element", CELLS[2])
def test_linear_fields_are_reproduced(element, convention):
    mat = Material(convention=convention)
    mesh = distorted(element)
    u = lambda p: (p - 0.5e-3) @ GRAD_U.T + [1e-6, -2e-6]
    c = lambda p: 5.0 + (p - 0.5e-3) @ G_C
    eps = np.array([GRAD_U[0, 0], GRAD_U[1, 1], GRAD_U[0, 1] + GRAD_U[1, 0]])
    # plane strain from E and ν (written here, not taken from hydrolab.model): β = 1
    lam, mu = mat.E * mat.nu / ((1 + mat.nu) * (1 - 2 * mat.nu)), mat.E / (2 * (1 + mat.nu))
    c_voigt, beta = np.array([[lam + 2 * mu, lam, 0], [lam, lam + 2 * mu, 0], [0, 0, mu]]), 1.0
    sig = c_voigt @ eps                                 # elastic part, uniform
    p_chem = lambda p: mat.chi * mat.RT * beta * c(p)
    dirichlet = tuple(Dirichlet(f, side, Field(lambda p, t, k=k: u(p)[:, k]))
                      for side in ("left", "bottom", "right") for k, f in enumerate(("ux", "uy")))
    dirichlet += tuple(Dirichlet("c", s, Field(lambda p, t: c(p))) for s in ("left", "bottom", "right", "top"))
    body = Field(lambda p, t: np.tile(-mat.chi * mat.RT * beta * G_C, (p.shape[0], 1)))
    top = traction("top", Field(lambda p, t: sig[2] + 0 * p[:, 0]),
                   Field(lambda p, t: sig[1] + p_chem(p)))
    prob = Problem(mesh, get(element), mat, dirichlet=dirichlet, tractions=(top,),
                        initial_c=c, body_force=body)
    for t, s in integrate(prob, [0.0, 10.0, 20.0], "backward-euler"):
        assert np.max(np.abs(s.u - u(mesh.nodes))) < 1e3 * np.finfo(float).eps * np.abs(u(mesh.nodes)).max()
        assert np.max(np.abs(s.c - c(mesh.nodes))) < 1e3 * np.finfo(float).eps * np.abs(c(mesh.nodes)).max()
