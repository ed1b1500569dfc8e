"""The outputs of a run without a stationary state (the flux load), recomputed from the nodal
state by another path: node values for probes, central differences of the interpolated
fields for strains and fluxes (exact to round-off for the polynomials inside one cell: a
central difference is exact up to quadratics along its direction), the 3D law
σ = λ tr(ε) I + 2μ ε + χ RT c I on those strains for the stress, and a Gauss quadrature of
½ ε·Cε + ½ (RT/c0) c² for the energy.  Each returns the relative difference.

Rung 2 (``model = "finite-strain"``) in 2D, written out here from its definition: F = I + ∂u/∂X
from the differenced gradient (F_33 = 1 in plane strain, 1 + u_r/R on a body of revolution),
the Cauchy stress of the compressible neo-Hookean gel σ = (μ (B − I) + Λ ln J I) / J
+ χ RT c I (B = F Fᵀ, J = det F), the nominal flux −D J C⁻¹ ∇_X c (C = FᵀF, its in-plane
block), and the content a Gauss quadrature of (c0 + c) J − c0 with J from those differences;
each at the run's state and again with a homogeneous finite deformation (:data:`STRETCH`,
stretches of 5 %, shear) added to its u, where neither the pull-back nor the shear is small.
"""
from __future__ import annotations

import numpy as np

from ...fem.geometry import geometry
from ...post import energy, interpolate, ion_content, ion_flux, strain, stress
from ...problem import assemble_system
from .exact import cauchy_tensor, neo_hookean
from .scene import probe_points
from .scenario import A

RECOMPUTED = ("probes", "strain", "stress", "flux", "content", "energy")
H = 1e-6 * A                                 # m: the central differences' half step


def _field(problem, values, pts):
    return interpolate(problem.mesh, problem.element, values, pts)


def gradient(problem, values, pts) -> np.ndarray:
    """∂v/∂x_j by central differences: (n_p, dim) for nodal values (n,), (n_p, k, dim) for
    (n, k)."""
    out = []
    for j in range(problem.mesh.dim):
        step = np.zeros(problem.mesh.dim)
        step[j] = H
        out.append((_field(problem, values, pts + step) - _field(problem, values, pts - step)) / (2 * H))
    return np.stack(out, axis=-1)


def strains(problem, u, pts) -> np.ndarray:
    """Voigt strains (the code's order) from differences of u."""
    if problem.mesh.dim == 1:
        return gradient(problem, u, pts)[:, :1]
    g = gradient(problem, u.reshape(problem.mesh.n_nodes, 2), pts)       # (n_p, 2, 2)
    plane = np.stack([g[:, 0, 0], g[:, 1, 1], g[:, 0, 1] + g[:, 1, 0]], axis=1)
    if problem.plane != "axisymmetric":
        return plane
    hoop = _field(problem, u.reshape(problem.mesh.n_nodes, 2), pts)[:, 0] / pts[:, 0]
    return np.column_stack([plane, hoop])


def deformation(problem, u, pts) -> np.ndarray:
    """F (n_p, 3, 3) of a 2D mesh from differences of u: I + ∂u/∂X in the plane, F_33 = 1
    (plane strain) or 1 + u_r/R (the hoop stretch, a body of revolution)."""
    nodal = u.reshape(problem.mesh.n_nodes, 2)
    f = np.zeros((len(pts), 3, 3))
    f[:, :2, :2] = np.eye(2) + gradient(problem, nodal, pts)
    f[:, 2, 2] = 1.0 + (_field(problem, nodal, pts)[:, 0] / pts[:, 0]
                        if problem.plane == "axisymmetric" else 0.0)
    return f


def finite_cauchy(problem, f: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Rung 2's Cauchy stress (Voigt, the code's order: xx, yy, xy and the hoop θθ last on a
    body of revolution) at deformation gradients f (n_p, 3, 3) and concentrations c (n_p,):
    :func:`~hydrolab.verify.pairs.exact.cauchy_tensor`."""
    sig = cauchy_tensor(problem.material, f, c)
    out = [sig[:, 0, 0], sig[:, 1, 1], sig[:, 0, 1]]
    return np.column_stack(out + ([sig[:, 2, 2]] if problem.plane == "axisymmetric" else []))


def finite_flux(problem, f: np.ndarray, grad_c: np.ndarray) -> np.ndarray:
    """Rung 2's nominal flux −D J C⁻¹ ∇_X c (n_p, 2), C = FᵀF's in-plane block."""
    j = np.linalg.det(f)
    plane = f[:, :2, :2]
    c_inv = np.linalg.inv(np.transpose(plane, (0, 2, 1)) @ plane)
    return -problem.material.D * j[:, None] * np.einsum("pij,pj->pi", c_inv, grad_c)


def law(problem, eps: np.ndarray, c: np.ndarray) -> np.ndarray:
    """The 3D law on the strains a mesh carries (Voigt, Pa): ε_zz = 0 in plane strain and in
    1D (with ε_yy = 0), σ_zz = 0 in plane stress; rung 2 in 1D the neo-Hookean P_el."""
    m = problem.material
    chem = m.chi * m.RT * c
    if problem.mesh.dim == 1:
        if problem.model == "finite-strain":
            return (neo_hookean(1 + eps[:, 0]) + chem)[:, None]
        return ((m.lam + 2 * m.mu) * eps[:, 0] + chem)[:, None]
    normal = eps[:, [0, 1, 3]] if problem.plane == "axisymmetric" else eps[:, :2]
    if problem.plane == "stress":                     # σ_zz = 0 gives ε_zz
        ezz = -(m.lam * normal.sum(axis=1) + chem) / (m.lam + 2 * m.mu)
        normal = np.column_stack([normal, ezz])
    tr = normal.sum(axis=1)
    sig = m.lam * tr[:, None] + 2 * m.mu * normal + chem[:, None]
    out = np.column_stack([sig[:, 0], sig[:, 1], m.mu * eps[:, 2]])
    return np.column_stack([out, sig[:, 2]]) if problem.plane == "axisymmetric" else out


def quadrature_energy(problem, capacity: str, u, c) -> float:
    """½ ∫ ε·Cε + ½ (RT/c0) Σ X c² by Gauss quadrature of the strains at its points (the
    consistent X, or the row sums ∫ φ_i for the lumped one; X holds plane stress's capacity)."""
    m, mesh, el = problem.material, problem.mesh, problem.element
    axi = problem.plane == "axisymmetric"
    geo, pts, w = _gauss(problem)
    eps = strain(problem, u, pts)
    lam, cap = m.lam, 1.0
    if problem.plane == "stress":
        lam, cap = 2 * m.lam * m.mu / (m.lam + 2 * m.mu), 1 - m.chi * m.RTc0 / (m.lam + 2 * m.mu)
    normal = eps if mesh.dim == 1 else (eps[:, [0, 1, 3]] if axi else eps[:, :2])
    shear = 0.0 if mesh.dim == 1 else eps[:, 2] ** 2
    density = 0.5 * (lam * normal.sum(axis=1) ** 2 + 2 * m.mu * (normal**2).sum(axis=1) + m.mu * shear)
    c_q = (c[mesh.cells] @ geo.N.T).ravel()
    if capacity == "lumped":
        mass = np.bincount(mesh.cells.ravel(), (geo.wdet @ geo.N).ravel(), minlength=mesh.n_nodes)
        chemical = float(mass @ c**2)
    else:
        chemical = float(w @ c_q**2)
    return float(w @ density) + 0.5 * m.RT / m.c0 * cap * chemical


def _gauss(problem, degree: int | None = None):
    el, mesh = problem.element, problem.mesh
    geo = geometry(el, mesh.nodes[mesh.cells], 2 * el.order + 2 if degree is None else degree,
                   axisymmetric=problem.plane == "axisymmetric")
    return geo, geo.points.reshape(-1, mesh.dim), geo.wdet.ravel()


def volume_strain(problem, eps: np.ndarray, c: np.ndarray) -> np.ndarray:
    """ε_v = tr ε in 3D from the Voigt strains: plane stress's ε_zz from σ_zz = 0."""
    m = problem.material
    if problem.mesh.dim == 1:
        return eps[:, 0]
    if problem.plane == "axisymmetric":
        return eps[:, 0] + eps[:, 1] + eps[:, 3]
    plane = eps[:, 0] + eps[:, 1]
    if problem.plane == "stress":
        return plane - (m.lam * plane + m.chi * m.RT * c) / (m.lam + 2 * m.mu)
    return plane


def quadrature_content(problem, u, c) -> float:
    """∫ (c + c0 ε_v), plus ∫ c ε_v for rung 1 ((c0 + c)(1 + ε_v) − c0), by a Gauss rule of
    the strains at its points; rung 2 in 2D: ∫ (c0 + c) J − c0, J = det F of the differenced
    gradient (:func:`deformation`), by a rule exact for its polynomial integrand (J (c0 + c),
    times r on a body of revolution: r J = (r + u_r) det of F's in-plane block)."""
    if problem.model == "finite-strain" and problem.mesh.dim == 2:
        geo, pts, w = _gauss(problem, 4 * problem.element.order + 2)
        c_q = (c[problem.mesh.cells] @ geo.N.T).ravel()
        j = np.linalg.det(deformation(problem, u, pts))
        return float(w @ ((problem.material.c0 + c_q) * j - problem.material.c0))
    geo, pts, w = _gauss(problem)
    c_q = (c[problem.mesh.cells] @ geo.N.T).ravel()
    ev = volume_strain(problem, strain(problem, u, pts), c_q)
    density = c_q + problem.material.c0 * ev + (0.0 if problem.model == "linear" else c_q * ev)
    return float(w @ density)


#: the outputs of rung 2 in 2D recomputed also at a finitely stretched state
FINITE = ("stress", "flux", "content")
#: ∂u/∂X (rows u_x, u_y or u_r, u_z) of the homogeneous deformation added for that state: a
#: flux run's own deformation is a near-isotropic swelling of 1e-4, where J C⁻¹ − I is 1e-7
#: and the shear nil; u_r = 0.05 r on a body of revolution (u_r = 0 on the axis)
STRETCH = {"strain": ((0.05, 0.02), (0.01, -0.03)), "axisymmetric": ((0.05, 0.0), (0.01, -0.03))}


def stretched(problem) -> np.ndarray:
    """The nodal u (n_u,) of the homogeneous deformation :data:`STRETCH` (a linear field:
    every element interpolates it exactly)."""
    return (problem.mesh.nodes @ np.array(STRETCH[problem.plane]).T).ravel()


def _content(problem, u, c) -> float:
    want = quadrature_content(problem, u, c)
    scale = problem.material.c0 * np.abs(problem.mesh.nodes).max() ** problem.mesh.dim
    return abs(ion_content(problem, u, c) - want) / max(abs(want), 1e-3 * scale)


def _finite(kind: str, problem, u, c, pts) -> float:
    """Rung 2's output ``kind`` in 2D at the state (u, c) against its recomputation."""
    if kind == "content":
        return _content(problem, u, c)
    f = deformation(problem, u, pts)
    if kind == "stress":
        got, want = stress(problem, u, c, pts), finite_cauchy(problem, f, _field(problem, c, pts))
    else:
        got, want = ion_flux(problem, c, pts, u=u), finite_flux(problem, f, gradient(problem, c, pts))
    return float(np.abs(got - want).max() / np.abs(want).max())


def recomputed(kind: str, config: dict, problem, st) -> float:
    """The relative difference of output ``kind`` from its recomputation."""
    pts = probe_points("1d" if problem.mesh.dim == 1 else problem.plane)
    if kind == "probes":
        nodes = problem.mesh.nodes[[1, problem.mesh.n_nodes - 2]]
        u_nodal = st.u.reshape(problem.mesh.n_nodes, -1)[[1, problem.mesh.n_nodes - 2]]
        got_u = _field(problem, st.u.reshape(problem.mesh.n_nodes, -1), nodes)
        got_c = _field(problem, st.c, nodes)
        return max(float(np.abs(got_u - u_nodal).max() / max(np.abs(st.u).max(), 1e-30)),
                   float(np.abs(got_c - st.c[[1, problem.mesh.n_nodes - 2]]).max() / np.abs(st.c).max()))
    eps = strains(problem, st.u, pts)
    if kind == "strain":
        return float(np.abs(strain(problem, st.u, pts) - eps).max() / np.abs(eps).max())
    if problem.model == "finite-strain" and problem.mesh.dim == 2 and kind in FINITE:
        stretch = stretched(problem).reshape(np.shape(st.u))
        return max(_finite(kind, problem, u, st.c, pts) for u in (st.u, st.u + stretch))
    if kind == "stress":
        want = law(problem, eps, _field(problem, st.c, pts))
        return float(np.abs(stress(problem, st.u, st.c, pts) - want).max() / np.abs(want).max())
    if kind == "flux":
        want = -problem.material.D * gradient(problem, st.c, pts)
        if problem.model == "finite-strain":                         # 1D: −D (∂c/∂X) / λ
            want = want / (1 + eps)
        return float(np.abs(ion_flux(problem, st.c, pts, u=st.u) - want).max() / np.abs(want).max())
    if kind == "content":
        return _content(problem, st.u, st.c)
    want = quadrature_energy(problem, config["capacity"], st.u, st.c)
    return abs(energy(assemble_system(problem, config["capacity"]), st.u, st.c) - want) / abs(want)


__all__ = ["RECOMPUTED", "deformation", "finite_cauchy", "finite_flux", "gradient", "law",
           "quadrature_content", "quadrature_energy", "recomputed", "strains", "volume_strain"]
