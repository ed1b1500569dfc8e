"""The 2D coupled problem (plane strain by default, plane stress as an option) and its
assembled system, Eqs. (28)-(35) in 2D.

Plane stress (σ_zz = 0) condenses ε_zz = −(λ tr ε + χRTc)/(λ+2μ) out of the 3D law, which
gives λ* = 2λμ/(λ+2μ) in C, the coupling factor β = 2μ/(λ+2μ) on both M blocks and the
capacity X scaled by 1 − χRTc0/(λ+2μ) (derived in ``05_fe_2d``).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Callable, Union

import numpy as np
import scipy.sparse as sp

from .assembly import assemble, assemble_rect, lump
from .boundary import Dirichlet, DirichletDofs, Field, as_time_function, check_boundaries, evaluate
from .elements import plane_matrices as pm
from .elements.plane import PlaneElement
from .material import Material
from .mesh import Mesh
from .system import CAPACITIES

PLANES = ("strain", "stress")
FIELDS_2D = ("ux", "uy", "c")
InitialC = Union[float, dict, Callable[[np.ndarray], np.ndarray]]


@dataclass(frozen=True)
class Load2D:
    """A traction t̄ = σ·n on the total stress (Pa, ``value`` = (t_x, t_y)) or an outward ion
    flux q̄ (mol/(m² s), ``value`` a scalar) on the facets of ``boundary``."""

    boundary: str
    value: object

    def components(self) -> tuple:
        v = self.value if isinstance(self.value, (tuple, list)) else (self.value,)
        return tuple(as_time_function(c) for c in v)


def traction(boundary: str, tx=0.0, ty=0.0) -> Load2D:
    """Traction (t_x, t_y) in Pa on ``boundary``; numbers or time functions."""
    return Load2D(boundary, (tx, ty))


def flux(boundary: str, q) -> Load2D:
    """Outward ion flux q̄ = J·n in mol/(m² s) on ``boundary``."""
    return Load2D(boundary, q)


def rollers(*boundaries: str) -> tuple:
    """Symmetry planes: zero normal displacement on the named sides of a rectangle."""
    normal = {"left": "ux", "right": "ux", "bottom": "uy", "top": "uy"}
    bad = [b for b in boundaries if b not in normal]
    if bad:
        raise ValueError(f"boundaries {bad} out of range: allowed {sorted(normal)}")
    return tuple(Dirichlet(normal[b], b, 0.0) for b in boundaries)


def plane_constitutive(material: Material, plane: str = "strain") -> tuple[np.ndarray, float, float]:
    """Voigt C (3, 3) in Pa, coupling factor β and capacity factor of a plane model.

    Plane strain: C(λ, μ), β = 1, capacity 1.  Plane stress: C(λ*, μ) with
    λ* = 2λμ/(λ+2μ), β = 2μ/(λ+2μ), capacity 1 − χRTc0/(λ+2μ).
    """
    if plane not in PLANES:
        raise ValueError(f"plane = {plane!r} is out of range: allowed one of {PLANES}")
    m = material
    lam, mu = m.lam, m.mu
    beta, capacity = 1.0, 1.0
    if plane == "stress":
        beta = 2 * mu / (lam + 2 * mu)
        capacity = 1.0 - m.chi * m.RTc0 / (lam + 2 * mu)
        lam = 2 * lam * mu / (lam + 2 * mu)
    c = np.array([[lam + 2 * mu, lam, 0.0], [lam, lam + 2 * mu, 0.0], [0.0, 0.0, mu]])
    return c, beta, capacity


@dataclass(frozen=True)
class PlateProblem:
    """A coupled problem on a 2D mesh.

    Attributes
    ----------
    mesh, element : the 2D mesh and its :class:`PlaneElement`.
    material : the :class:`Material`.
    dirichlet : tuple of :class:`Dirichlet` with fields "ux", "uy" or "c".
    tractions, fluxes : tuples of :class:`Load2D` (see :func:`traction`, :func:`flux`).
    initial_c : mol/m³: a number, {region name: value} (cells in no region start at 0; a
        node takes the area-weighted mean of its cells' values, so with linear elements ∫c
        is exactly that of the piecewise-constant field, on any mesh), or a callable of node coordinates
        (n_nodes, 2).
    plane : "strain" (default) or "stress".
    body_force : :class:`Field` of (f_x, f_y) as ``fn(points, t) -> (n, 2)`` in N/m³, the f_i
        of Eq. (19); or None.
    integration : "full" (default) or "selective": the volumetric part λ (tr ε)² of K_s with
        the reduced Gauss rule (1 point for Q4, 2 × 2 for Q9; Hughes, *The Finite Element
        Method*, §4.4), the cure for volumetric locking as ν → 1/2 in plane strain.
    source : :class:`Field` of an ion source in mol/(m³ s) added to the right of (20) (not
        in the paper; used by manufactured solutions); or None.
    """

    mesh: Mesh
    element: PlaneElement
    material: Material
    dirichlet: tuple = ()
    tractions: tuple = ()
    fluxes: tuple = ()
    initial_c: InitialC = 0.0
    plane: str = "strain"
    body_force: Field | None = None
    source: Field | None = None
    integration: str = "full"

    def __post_init__(self):
        if self.integration not in ("full", "selective"):
            raise ValueError(f"integration = {self.integration!r} is out of range: allowed "
                             "'full' or 'selective'")
        if self.integration == "selective" and self.element.reference != "quad":
            raise ValueError(f"integration = 'selective' is out of range for element "
                             f"{self.element.name}: allowed for q4 and q9")
        if self.plane not in PLANES:
            raise ValueError(f"plane = {self.plane!r} is out of range: allowed one of {PLANES}")
        self.material.check_well_posed(*self.well_posedness_modulus())
        check_boundaries(self.mesh, self.element, self.dirichlet, (*self.tractions, *self.fluxes),
                         FIELDS_2D, self.mesh.facets)
        n = self.mesh.n_nodes                          # refuse two values on one dof now
        offset = {"ux": lambda k: 2 * k, "uy": lambda k: 2 * k + 1, "c": lambda k: 2 * n + k}
        DirichletDofs(self.dirichlet, self.mesh.boundaries, self.mesh.nodes,
                      lambda field, nodes: offset[field](nodes))
        self._check_rigid_motion()

    def _check_rigid_motion(self) -> None:
        """Refuse displacement conditions that leave a rigid motion free (K_s singular).

        The rigid motions (1, 0), (0, 1), (−y, x) restricted to the fixed displacement dofs
        must be independent: rank 3 of the (n_fixed, 3) matrix of their values there.
        """
        xy = self.mesh.nodes - self.mesh.nodes.mean(axis=0)
        xy = xy / max(np.abs(xy).max(), 1e-300)
        rows = []
        for d in self.dirichlet:
            nodes = self.mesh.boundaries[d.boundary]
            if d.field == "ux":
                rows.append(np.column_stack([np.ones(nodes.size), 0 * nodes, -xy[nodes, 1]]))
            elif d.field == "uy":
                rows.append(np.column_stack([0 * nodes, np.ones(nodes.size), xy[nodes, 0]]))
        rank = np.linalg.matrix_rank(np.concatenate(rows), tol=1e-9) if rows else 0
        if rank < 3:
            raise ValueError(f"dirichlet: the displacement conditions fix {rank} of the 3 rigid "
                             "motions (x and y translation, rotation), so u is not determined; "
                             "allowed: conditions on u_x and u_y that fix all three")

    def well_posedness_modulus(self) -> tuple[float, str]:
        """The smallest modulus any 2D scene leaves: λ+μ (plane strain), K (plane stress).

        Cε:ε ≥ (λ+μ)(tr ε)² for every plane strain ε, with equality for uniform in-plane
        swelling of a free plate; see ``02_governing`` and ``05_fe_2d``.
        """
        m = self.material
        if self.plane == "strain":
            return m.plane_strain_bulk, "free plane-strain plate (λ+μ)"
        return m.bulk, "free plane-stress plate (bulk modulus K)"

    def constitutive(self) -> tuple[np.ndarray, float, float]:
        """Voigt C (3, 3) in Pa, coupling factor β and capacity factor; see
        :func:`plane_constitutive`."""
        return plane_constitutive(self.material, self.plane)

    def initial_concentration(self) -> np.ndarray:
        """Initial c at the nodes, (n_nodes,) in mol/m³."""
        xy = self.mesh.nodes
        if callable(self.initial_c):
            return np.asarray(self.initial_c(xy), dtype=float) * np.ones(xy.shape[0])
        if isinstance(self.initial_c, dict):
            return self._from_regions(self.initial_c)
        return np.full(xy.shape[0], float(self.initial_c))


    def _from_regions(self, values: dict) -> np.ndarray:
        mesh = self.mesh
        per_cell = np.zeros(mesh.n_el)
        for name, value in values.items():
            if name not in mesh.regions:
                raise ValueError(f"initial_c: region {name!r} out of range: allowed one of "
                                 f"{sorted(mesh.regions)}")
            per_cell[mesh.regions[name]] = value
        area = pm.geometry(self.element, mesh.nodes[mesh.cells]).wdet.sum(axis=1)
        num, den = np.zeros(mesh.n_nodes), np.zeros(mesh.n_nodes)
        np.add.at(num, mesh.cells, (area * per_cell)[:, None])
        np.add.at(den, mesh.cells, area[:, None])
        return num / den


@dataclass(frozen=True)
class PlateSystem:
    """Assembled blocks: K_s (2n × 2n), K_c, X (n × n), M (2n × n); CSR."""

    problem: PlateProblem
    K_s: sp.csr_matrix
    K_c: sp.csr_matrix
    M: sp.csr_matrix
    X: sp.csr_matrix
    beta: float

    @property
    def n_c(self) -> int:
        return self.problem.mesh.n_nodes

    @property
    def n_u(self) -> int:
        return 2 * self.n_c

    @property
    def u_shape(self) -> tuple:
        return (self.n_c, 2)

    @property
    def coupling(self) -> float:
        """χ RT β (J/mol): the factor of M in (31)."""
        m = self.problem.material
        return m.chi * m.RT * self.beta

    @property
    def storage_coupling(self) -> float:
        """c0 β (mol/m³): the factor of Mᵀ in (32)."""
        return self.problem.material.c0 * self.beta

    def initial_c(self) -> np.ndarray:
        return self.problem.initial_concentration()

    def loads(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """F_s (N/m per unit thickness, (2n,)) and F_c (mol/(m s), (n,)) at t; Eq. (35)."""
        f_s, f_c = np.zeros(self.n_u), np.zeros(self.n_c)
        for load in self.problem.tractions:
            for comp, value in enumerate(load.components()):
                nodes, w = self._edge_weights(load.boundary, value, t)
                np.add.at(f_s, 2 * nodes + comp, w)
        for load in self.problem.fluxes:
            nodes, w = self._edge_weights(load.boundary, load.components()[0], t)
            np.add.at(f_c, nodes, -w)
        self._add_volume_loads(t, f_s, f_c)
        return f_s, f_c

    @cached_property
    def _edges(self) -> dict:
        """Per boundary: shape functions (nq, nfn), weights·length (n_f, nq), points (n_f·nq, 2)."""
        out = {}
        for name, facets in self.problem.mesh.facets.items():
            coords = self.problem.mesh.nodes[facets]
            n, wlen = pm.edge_geometry(self.problem.element.edge_element, coords)
            out[name] = (n, wlen, np.einsum("qa,fai->fqi", n, coords).reshape(-1, 2))
        return out

    def _edge_weights(self, boundary: str, value, t: float):
        """Facet node ids (n_f·nfn,) and ∫ N v ds of each, v the load's value on the edge."""
        n, wlen, points = self._edges[boundary]
        v = evaluate(value, points, t).reshape(wlen.shape)
        return self.problem.mesh.facets[boundary].ravel(), ((wlen * v) @ n).ravel()

    def _add_volume_loads(self, t: float, f_s: np.ndarray, f_c: np.ndarray) -> None:
        """∫ N f dA into F_s and ∫ N s dA into F_c (Eq. (35) and the manufactured source)."""
        p = self.problem
        if p.body_force is None and p.source is None:
            return
        geo, points = self._volume_quadrature
        cells = p.mesh.cells
        if p.body_force is not None:
            f = np.asarray(p.body_force.fn(points.reshape(-1, 2), t)).reshape(*geo.wdet.shape, 2)
            nodal = np.einsum("eq,qa,eqi->eai", geo.wdet, geo.N, f)
            np.add.at(f_s, 2 * cells, nodal[..., 0])
            np.add.at(f_s, 2 * cells + 1, nodal[..., 1])
        if p.source is not None:
            s = p.source.at(points.reshape(-1, 2), t).reshape(geo.wdet.shape)
            np.add.at(f_c, cells, np.einsum("eq,qa,eq->ea", geo.wdet, geo.N, s))

    @cached_property
    def _volume_quadrature(self):
        p = self.problem
        coords = p.mesh.nodes[p.mesh.cells]
        geo = pm.geometry(p.element, coords, 2 * p.element.order + 2)
        return geo, np.einsum("qa,eai->eqi", geo.N, coords)

    @cached_property
    def _dirichlet(self) -> DirichletDofs:
        offset = {"ux": lambda k: 2 * k, "uy": lambda k: 2 * k + 1, "c": lambda k: self.n_u + k}
        return DirichletDofs(self.problem.dirichlet, self.problem.mesh.boundaries,
                             self.problem.mesh.nodes, lambda field, nodes: offset[field](nodes))

    def fixed(self) -> np.ndarray:
        """Indices into y = [u, c] of the Dirichlet dofs (sorted, each once)."""
        return self._dirichlet.ids

    def fixed_values(self, t: float) -> np.ndarray:
        """Dirichlet values at time t, in the order of :meth:`fixed`."""
        return self._dirichlet.values(t)


def assemble_plate(problem: PlateProblem, capacity: str = "consistent") -> PlateSystem:
    """Assemble K_s, K_c, M, X (Eqs. (33)-(34)) for all elements at once."""
    if capacity not in CAPACITIES:
        raise ValueError(f"capacity = {capacity!r} is out of range: allowed one of {CAPACITIES}")
    if capacity == "lumped" and problem.element.name == "t6":
        raise ValueError("capacity = 'lumped' is out of range for element t6 (its row sums "
                         "vanish at the corners); allowed 'consistent'")
    mesh, el, mat = problem.mesh, problem.element, problem.material
    c_voigt, beta, cap = problem.constitutive()
    n, n_el = mesh.n_nodes, mesh.n_el
    geo = pm.geometry(el, congruent_cells(mesh.nodes[mesh.cells]))
    stack = lambda a: np.broadcast_to(a, (n_el,) + a.shape[1:])     # one cell stands for all
    udofs = np.stack([2 * mesh.cells, 2 * mesh.cells + 1], axis=-1).reshape(n_el, -1)
    X = cap * assemble(mesh.cells, stack(pm.mass(geo)), n)
    return PlateSystem(problem,
                       K_s=assemble(udofs, stack(_elastic(problem, geo, c_voigt)), 2 * n),
                       K_c=assemble(mesh.cells, stack(mat.D * pm.diffusion(geo)), n),
                       M=assemble_rect(udofs, mesh.cells, stack(pm.coupling(geo)), (2 * n, n)),
                       X=lump(X) if capacity == "lumped" else X.tocsr(),
                       beta=beta)


def _elastic(problem: PlateProblem, geo, c_voigt: np.ndarray) -> np.ndarray:
    """K_s element matrices; with selective integration the λ (tr ε)² part uses the reduced
    rule (degree 2·order − 2 instead of 2·order)."""
    if problem.integration == "full":
        return pm.elastic(geo, c_voigt)
    lam = c_voigt[0, 1]
    m = np.array([1.0, 1.0, 0.0])
    coords = problem.mesh.nodes[problem.mesh.cells]
    if geo.G.shape[0] == 1:
        coords = coords[:1]
    reduced = pm.geometry(problem.element, coords, 2 * problem.element.order - 2)
    return pm.elastic(geo, c_voigt - lam * np.outer(m, m)) + pm.elastic(reduced, lam * np.outer(m, m))


def congruent_cells(coords: np.ndarray) -> np.ndarray:
    """``coords`` (n_el, nen, 2), or its first cell alone (1, nen, 2) when every cell is a
    translate of it (uniform structured meshes): its element matrices then serve all."""
    rel = coords - coords[:, :1]
    size = np.abs(rel[0]).max()
    return coords[:1] if np.abs(rel - rel[:1]).max() <= 1e-12 * size else coords
