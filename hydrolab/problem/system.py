"""The discrete system of Eqs. (31)-(32), assembled for all cells at once in any dimension.

Unknowns are y = [u (dim·n_nodes, interleaved per node), c (n_nodes)].  With χ the
convention's sign and β, the capacity factor and C from the constitutive case,

    K_s u + χ RT β M c = F_s                  (31), equilibrium at every time
    c0 β Mᵀ u̇ + X ċ + K_c c = F_c             (32), with K_c = +∫ ∇Nᵀ D ∇N (positive)

K_c carries the sign derived in ``03_weak_form``; the printed (33) has the opposite one.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.sparse as sp

from ..fem import kernels
from ..fem.geometry import facet_geometry, geometry, rule_degree
from ..fem.normals import outward_normals
from .forms import DIFFUSION_TERMS, FacetLoad, Terms, facet_loads
from .plates import plate_dofs
from .timefunctions import Field, evaluate
from ..errors import InputError

CAPACITIES = ("consistent", "lumped")


def capacity_values(terms: Terms, capacity: str) -> np.ndarray:
    """X on the plan (nnz,): the capacity factor times "mass", row-sum lumped if chosen."""
    x = terms.capacity * terms["mass"]
    return terms.plan.lumped(x) if capacity == "lumped" else x


def assemble_system(problem, capacity: str = "consistent") -> "System":
    """The :class:`System` of ``problem`` with a "consistent" or row-sum "lumped" capacity."""
    if capacity not in CAPACITIES:
        raise InputError(f"capacity = {capacity!r} is out of range: allowed one of {CAPACITIES}")
    if capacity == "lumped" and not problem.element.lumping:
        raise InputError(f"capacity = 'lumped' is out of range for element {problem.element.name} "
                         "(its row sums vanish at the corners); allowed 'consistent'")
    return System(problem, capacity)


@dataclass(frozen=True)
class System:
    """A problem's terms with its capacity ("consistent" or "lumped"), the blocks of
    Eqs. (33)-(34) sliced from them when first asked for (K_s (n_u × n_u), M (n_u × n_c),
    K_c and X (n_c × n_c), CSR; β the coupling factor of the constitutive case), and what
    loads the system."""

    problem: object
    capacity: str = "consistent"

    @property
    def terms(self) -> Terms:
        return self.problem.terms

    @cached_property
    def K_s(self) -> sp.csr_matrix:
        """K_s (n_u × n_u), CSR, the term "elastic"."""
        return self.terms.block("elastic")

    @cached_property
    def K_c(self) -> sp.csr_matrix:
        """K_c (n_c × n_c), CSR, the terms :data:`~hydrolab.problem.forms.DIFFUSION_TERMS`."""
        return self.terms.block(*DIFFUSION_TERMS)

    @cached_property
    def M(self) -> sp.csr_matrix:
        """M (n_u × n_c), CSR, the term "coupling"."""
        return self.terms.block("coupling")

    @cached_property
    def X(self) -> sp.csr_matrix:
        """X (n_c × n_c), CSR, as the capacity chose (:func:`capacity_values`)."""
        return self.terms.plan.block(self.x_values(), "c", "c")

    @property
    def beta(self) -> float:
        return self.terms.beta

    def row_values(self) -> dict:
        """The values of the three row blocks every scheme combines, on the rows of the plan
        they live on: "equilibrium" K_s + χRTβ M (the u rows, ``plan.nnz_u`` entries),
        "capacity" c0β Mᵀ + X and "diffusion" K_c, facet forms included (the c rows)."""
        t = self.terms
        capacity = {("c", "u"): self.storage_coupling * t["storage"], ("c", "c"): self.x_values()}
        return {"equilibrium": t.placed({"elastic": 1.0, "coupling": self.coupling}, "u"),
                "capacity": t.plan.place(capacity, "c"),
                "diffusion": t.placed(dict.fromkeys(DIFFUSION_TERMS, 1.0), "c")}

    def x_values(self) -> np.ndarray:
        """X on the plan (nnz,) (:func:`capacity_values`)."""
        return capacity_values(self.terms, self.capacity)

    @cached_property
    def n_c(self) -> int:
        return self.problem.mesh.n_nodes

    @cached_property
    def n_u(self) -> int:
        return self.problem.mesh.dim * self.n_c

    @cached_property
    def u_shape(self) -> tuple:
        """(n_nodes,) in 1D, (n_nodes, dim) otherwise."""
        dim = self.problem.mesh.dim
        return (self.n_c,) if dim == 1 else (self.n_c, dim)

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
        """F_s (n_u,) and F_c (n_c,) at time t (s), Eq. (35): tractions and fluxes on facets,
        the body force and the ion source over the cells.  A load uniform in space is its
        time function's value times a vector assembled once."""
        f_s, f_c = np.zeros(self.n_u), np.zeros(self.n_c)
        for fn, field, unit in self._uniform_loads:
            v = fn(t)
            if v:
                (f_s if field == "u" else f_c)[:] += v * unit
        for load in self._field_loads:
            self._add_facet_term(f_s, f_c, t, load)
        for group, pl in zip(self.ties(), self.problem.plates):
            f_s[group[0]] += pl.force(t)              # the resultant, on the plate's unknown
        self._add_volume_loads(t, f_s, f_c)
        return f_s, f_c

    def _add_facet_term(self, f_s, f_c, t, load: FacetLoad, value=None) -> None:
        """Add weight·∫ N v dS of one facet load (v its value at t, or ``value``) into F_s or
        F_c."""
        dim, value = self.problem.mesh.dim, load.value if value is None else value
        if load.component == "normal":
            nodes, w = self._facet_weights(load.boundary, value, t, self._normals(load.boundary))
            for k in range(dim):
                np.add.at(f_s, dim * nodes + k, load.weight * w[:, k])
        elif load.field == "u":
            nodes, w = self._facet_weights(load.boundary, value, t)
            np.add.at(f_s, dim * nodes + load.component, load.weight * w)
        else:
            nodes, w = self._facet_weights(load.boundary, value, t)
            np.add.at(f_c, nodes, load.weight * w)

    @cached_property
    def _field_loads(self) -> list:
        """The facet loads whose value is a Field (evaluated at the facet points each time)."""
        return [load for load in facet_loads(self.problem) if isinstance(load.value, Field)]

    @cached_property
    def _uniform_loads(self) -> list:
        """(time function, field, unit vector) of each facet load uniform in space: the
        load of value 1 assembled once."""
        out = []
        for load in facet_loads(self.problem):
            if not isinstance(load.value, Field):
                f_s, f_c = np.zeros(self.n_u), np.zeros(self.n_c)
                self._add_facet_term(f_s, f_c, 0.0, load, value=lambda t: 1.0)
                out.append((load.value, load.field, f_s if load.field == "u" else f_c))
        return out

    def ties(self) -> list[np.ndarray]:
        """Per rigid plate, the sorted indices into y of its nodes' normal dofs (one unknown;
        read-only arrays, made once: every step reads them)."""
        return self._ties

    @cached_property
    def plate_unknowns(self) -> np.ndarray:
        """The index into y of each rigid plate's shared unknown (its group's first dof),
        (n_plates,)."""
        return np.array([g[0] for g in self.ties()], dtype=int)

    @cached_property
    def _ties(self) -> list[np.ndarray]:
        groups = plate_dofs(self.problem)
        for g in groups:
            g.setflags(write=False)
        return groups

    @cached_property
    def _facets(self) -> dict:
        """Per boundary: shape functions (nq, nfn), weights·measure (n_f, nq), points."""
        mesh = self.problem.mesh
        facet = self.problem.element.facet
        out = {}
        for name, facets in mesh.facets.items():
            n, w, points = facet_geometry(facet, mesh.nodes[facets],
                                          axisymmetric=self.problem.case.axisymmetric)
            out[name] = (n, w, points.reshape(-1, mesh.dim))
        return out

    def _facet_weights(self, boundary: str, value, t: float, normals=None):
        """Facet node ids (n_f·nfn,) and ∫ N v dS of each, v the load's value there; with
        ``normals`` (n_f, nq, 2), ∫ N v n dS, (n_f·nfn, 2)."""
        n, w, points = self._facets[boundary]
        v = evaluate(value, points, t).reshape(w.shape)
        nodes = self.problem.mesh.facets[boundary].ravel()
        if normals is None:
            return nodes, ((w * v) @ n).ravel()
        return nodes, np.einsum("fq,fqi,qa->fai", w * v, normals, n).reshape(-1, 2)

    def _normals(self, boundary: str) -> np.ndarray:
        """Outward unit normals (n_f, nq, 2) at the facet points of ``boundary``."""
        if boundary not in self._normal_cache:
            mesh = self.problem.mesh
            self._normal_cache[boundary] = outward_normals(mesh.nodes, mesh.cells,
                                                           self.problem.element.name,
                                                           mesh.facets[boundary])
        return self._normal_cache[boundary]

    @cached_property
    def _normal_cache(self) -> dict:
        return {}

    @cached_property
    def _volume(self):
        p = self.problem
        return geometry(p.element, p.mesh.nodes[p.mesh.cells], rule_degree(p.element, "loads"),
                        axisymmetric=p.case.axisymmetric)

    def _add_volume_loads(self, t: float, f_s: np.ndarray, f_c: np.ndarray) -> None:
        """∫ N f into F_s and ∫ N s into F_c (Eq. (35) and the manufactured source)."""
        p = self.problem
        if p.body_force is None and p.source is None:
            return
        geo, cells, dim = self._volume, p.mesh.cells, p.mesh.dim
        points = geo.points.reshape(-1, dim)
        if p.body_force is not None:
            f = np.asarray(p.body_force.fn(points, t), dtype=float).reshape(*geo.wdet.shape, dim)
            nodal = kernels.load(geo, f)
            for comp in range(dim):
                np.add.at(f_s, dim * cells + comp, nodal[..., comp])
        if p.source is not None:
            np.add.at(f_c, cells, kernels.load(geo, p.source.at(points, t).reshape(geo.wdet.shape)))

    def fixed(self) -> np.ndarray:
        """Indices into y of the Dirichlet dofs (sorted, each once), (n_fixed,)."""
        return self.problem.dirichlet_dofs.ids

    def fixed_values(self, t: float) -> np.ndarray:
        """Dirichlet values at time t, (n_fixed,), in the order of :meth:`fixed`."""
        return self.problem.dirichlet_dofs.values(t)


__all__ = ["CAPACITIES", "System", "assemble_system", "capacity_values"]
