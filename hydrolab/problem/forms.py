"""The model's terms as named forms, and the one assembler that puts them on a problem's plan.

A form is a name, a test field, a trial field and a kernel that gives its element matrices
(all cells at once, :mod:`hydrolab.fem.kernels`).  The linear model, Eqs. (31)-(34):

============ ====== ====== =============================================================
name         test   trial  element matrix
============ ====== ====== =============================================================
"elastic"    u      u      ∫ B_uᵀ C B_u: K_s of (33) (the hoop row ε_θθ = u_r/r on a body of
                           revolution; with selective integration, λ (tr ε)² on the reduced rule)
"coupling"   u      c      ∫ B_vᵀ N, B_v = m·B_u: M of (34) (the hoop strain in m·ε)
"storage"    c      u      the coupling's transpose Mᵀ: how a volume change stores ions
"mass"       c      c      ∫ N Nᵀ: X of (34) divided by the capacity factor
"diffusion"  c      c      ∫ ∇Nᵀ D ∇N: K_c of (33), positive (the sign of 03_weak_form)
"membrane"   c      c      Σ over the membranes of h ∫_Γ N Nᵀ dS, a facet form (J·n = h c part)
============ ====== ====== =============================================================

Every term's values are one vector on the problem's :class:`~hydrolab.fem.plan.Plan`: the
schemes, Newton, the bounds and the post-processing combine terms by name, and a block
(K_s, M, …) is a slice of a term.  The loads (tractions, pressures, fluxes, the membranes'
bath) are the named facet linear forms of :func:`facet_loads`, evaluated by
:class:`~hydrolab.problem.System` with the volume sources.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, NamedTuple

import numpy as np
import scipy.sparse as sp

from ..errors import InputError

from ..fem import kernels
from ..fem.geometry import congruent_cells, facet_geometry, geometry, rule_degree
from ..fem.plan import Plan


@dataclass(frozen=True)
class Form:
    """A volume form: element matrices ``kernel(problem, geo)`` (n_el or 1, test dofs, trial
    dofs) with rows of the ``test`` field and columns of the ``trial`` field, or the
    transpose of the form named ``transpose_of``."""

    name: str
    test: str
    trial: str
    kernel: Callable | None = None
    transpose_of: str | None = None


def _elastic(problem, geo) -> np.ndarray:
    """K_s element matrices; with selective integration the λ (tr ε)² part uses the reduced
    rule (degree 2·order − 2 instead of 2·order; Hughes, *The Finite Element Method*, §4.4)."""
    c_voigt = problem.case.factors(problem.material)[0]
    if problem.integration == "full":
        return kernels.elastic(geo, c_voigt)
    lam = c_voigt[0, 1]
    m = np.asarray(problem.case.trace)
    coords = problem.mesh.nodes[problem.mesh.cells][: geo.G.shape[0]]
    reduced = geometry(problem.element, coords, rule_degree(problem.element, "reduced"),
                       axisymmetric=problem.case.axisymmetric)
    return (kernels.elastic(geo, c_voigt - lam * np.outer(m, m))
            + kernels.elastic(reduced, lam * np.outer(m, m)))


def _coupling(problem, geo) -> np.ndarray:
    return kernels.coupling(geo, problem.case.trace)


#: the volume forms of the linear model (module docstring); "storage" is "coupling" transposed
FORMS = (Form("elastic", "u", "u", _elastic),
         Form("coupling", "u", "c", _coupling),
         Form("storage", "c", "u", transpose_of="coupling"),
         Form("mass", "c", "c", lambda p, geo: kernels.mass(geo)),
         Form("diffusion", "c", "c", lambda p, geo: p.material.D * kernels.diffusion(geo)))

#: the facet forms: a name and its test and trial fields
FACET_FORMS = {"membrane": ("c", "c")}

#: the terms K_c sums: the diffusion row of every scheme, facet forms on the c rows included
DIFFUSION_TERMS = ("diffusion", "membrane")


@dataclass(frozen=True)
class Terms:
    """The assembled terms of a problem: ``values[name]`` on its block of ``plan`` (block nnz,)
    for every name of :data:`FORMS` and :data:`FACET_FORMS`; ``beta`` the coupling factor and ``capacity`` the
    capacity factor of the constitutive case (X = capacity · mass)."""

    plan: Plan
    values: dict
    beta: float
    capacity: float

    def __getitem__(self, name: str) -> np.ndarray:
        return self.values[name]

    def block(self, *names: str) -> sp.csr_matrix:
        """Σ of the named terms as their (test × trial) block, CSR (terms of one block)."""
        fields = {fields_of(n) for n in names}
        if len(fields) != 1:
            raise InputError(f"terms {names} lie in different blocks {sorted(fields)}")
        if len(names) == 1:                              # the term's own values, read-only
            values = self.values[names[0]].view()
            values.flags.writeable = False
        else:
            values = sum(self.values[n] for n in names)
        return self.plan.block(values, *fields.pop())

    def placed(self, weights: dict, rows: str | None = None) -> np.ndarray:
        """Σ w · term over ``weights`` {name: w} on the plan's pattern (its ``rows`` only, if
        given: see :meth:`~hydrolab.fem.plan.Plan.place`)."""
        blocks: dict = {}
        for name, w in weights.items():
            key = fields_of(name)
            blocks[key] = blocks.get(key, 0.0) + w * self.values[name]
        return self.plan.place(blocks, rows)


def fields_of(name: str) -> tuple[str, str]:
    """(test, trial) of the form named ``name``."""
    if name in FACET_FORMS:
        return FACET_FORMS[name]
    for f in FORMS:
        if f.name == name:
            return f.test, f.trial
    raise InputError(f"form = {name!r} is out of range: allowed one of "
                     f"{sorted([f.name for f in FORMS] + list(FACET_FORMS))}")


def assemble_terms(problem) -> Terms:
    """Every form of :data:`FORMS` and :data:`FACET_FORMS` of ``problem`` on its plan (one
    element matrix for all cells when the mesh is uniform; rings at other radii differ)."""
    mesh, el = problem.mesh, problem.element
    _, beta, capacity = problem.case.factors(problem.material)
    axi = problem.case.axisymmetric
    coords = mesh.nodes[mesh.cells]
    geo = geometry(el, coords if axi else congruent_cells(coords), rule_degree(el, "matrices", axi),
                   axisymmetric=axi)
    plan = Plan(mesh.cells, mesh.n_nodes, mesh.dim)
    matrices = {}
    for f in FORMS:
        matrices[f.name] = (matrices[f.transpose_of].transpose(0, 2, 1) if f.transpose_of
                            else f.kernel(problem, geo))
    values = {}
    for block in dict.fromkeys((f.test, f.trial) for f in FORMS):     # each block's slots once
        names = [f.name for f in FORMS if (f.test, f.trial) == block]
        sums = plan.sums(*block, [_for_all(matrices[n], mesh.n_el) for n in names])
        values.update(zip(names, sums))
    values["membrane"] = _membranes(problem, plan)
    return Terms(plan, values, beta, capacity)


def _for_all(matrices: np.ndarray, n_el: int) -> np.ndarray:
    """Element matrices of every cell (one cell standing for all of a uniform mesh)."""
    return np.broadcast_to(matrices, (n_el,) + matrices.shape[1:])


def _membranes(problem, plan: Plan) -> np.ndarray:
    """Σ over the membranes of h ∫_Γ N Nᵀ dS on the plan (zeros without membranes).  The
    facet rule is exact to degree 2·order + 1: the facet mass on straight facets, with the
    ring's 2πr on a body of revolution."""
    out = np.zeros(plan.block_nnz("c", "c"))
    for m in problem.membranes:
        facets = problem.mesh.facets[m.boundary]
        shape, w, _ = facet_geometry(problem.element.facet, problem.mesh.nodes[facets],
                                     axisymmetric=problem.case.axisymmetric)
        out += plan.values("c", "c", m.h * kernels.facet_mass(shape, w), plan.facet_pairs(facets))
    return out


class FacetLoad(NamedTuple):
    """A facet linear form: ``weight`` · ∫_Γ N v dS of ``value`` v (a number, a time
    function or a :class:`~hydrolab.problem.timefunctions.Field`) on ``boundary``, into the
    rows of ``field`` ("u": along ``component``, an index or "normal"; "c": component None);
    ``label`` names the condition it comes from in messages ("traction[0]", "membrane[1]")."""

    name: str
    value: object
    field: str
    weight: float
    boundary: str
    component: object
    label: str = ""


def facet_loads(problem) -> list[FacetLoad]:
    """The problem's facet loads, each a named linear form: "traction" (per component),
    "flux" (outward, so −), "pressure" (along −n) and "bath" (each membrane's +∫ h N c_bath)."""
    out = [FacetLoad("traction", value, "u", 1.0, load.boundary, comp, f"traction[{k}]")
           for k, load in enumerate(problem.tractions)
           for comp, value in enumerate(load.components())]
    out += [FacetLoad("flux", load.value, "c", -1.0, load.boundary, None, f"flux[{k}]")
            for k, load in enumerate(problem.fluxes)]
    out += [FacetLoad("pressure", load.value, "u", -1.0, load.boundary, "normal", f"pressure[{k}]")
            for k, load in enumerate(problem.pressures)]
    out += [FacetLoad("bath", m.c_bath, "c", m.h, m.boundary, None, f"membrane[{k}]")
            for k, m in enumerate(problem.membranes)]
    return out


__all__ = ["DIFFUSION_TERMS", "FACET_FORMS", "FORMS", "FacetLoad", "Form", "Terms", "assemble_terms", "facet_loads"]
