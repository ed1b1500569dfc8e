"""The statement of a coupled problem on a mesh of any dimension: element, material,
constitutive case, boundary conditions, initial concentration, volume loads."""
from __future__ import annotations

from dataclasses import InitVar, dataclass
from functools import cached_property
from typing import Callable, Union

import numpy as np

from ..fem.elements import Element
from ..fem.elements import get as get_element
from ..fem.geometry import geometry
from ..mesh import Mesh
from ..mesh.checks import check_cells
from ..model import Material, case_for
from .conditions import COMPONENT, DirichletDofs, displacement_fields, dof_map
from .initial import Boxes, Projected, project
from .ladder import check_model
from .axis import check_axis
from .plates import check_plates
from .shorthand import as_plates, shorthand_dirichlet
from .forms import assemble_terms
from .system import System
from .timefunctions import Field, bounds
from .wellposed import check_well_posed
from ..errors import InputError

InitialC = Union[float, dict, Callable[[np.ndarray], np.ndarray]]
INTEGRATIONS = ("full", "selective")


def _given_values(initial) -> list:
    """The numbers an initial concentration is given by (none for a function)."""
    if isinstance(initial, dict):
        return list(initial.values())
    if isinstance(initial, Projected):
        return list(initial.fn.values) if isinstance(initial.fn, Boxes) else []
    return [] if callable(initial) else [initial]


#: the initial states a problem can start from (:class:`Problem`'s ``initial_equilibrium``)
INITIAL_EQUILIBRIA = ("drained", "undrained")


@dataclass(frozen=True)
class Problem:
    """A coupled problem, Eqs. (19)-(20), on a 1D or 2D mesh.

    Attributes
    ----------
    mesh, element : the mesh and the :class:`~hydrolab.fem.elements.Element` of its cells
        (default: the one the mesh names).
    material : the :class:`~hydrolab.model.Material` (its convention sets the coupling sign;
        default ``Material()``, Table 1).
    dirichlet : tuple of :class:`Dirichlet` ("u" in 1D; "ux", "uy" in 2D; "c").
    tractions, fluxes : tuples of :class:`Traction` and :class:`Flux` on named facet sets.
    initial_c : mol/m³: a number; a callable of node coordinates (x (n,) in 1D, (n, 2) in
        2D), e.g. :class:`Piecewise`, interpolated at the nodes; a :class:`Projected`
        callable (e.g. of :class:`Boxes`), projected so that ∫c does not depend on the mesh;
        or {region name: value} (cells in no region start at 0; a node takes the
        measure-weighted mean of its cells' values, so with linear elements ∫c is exactly
        that of the piecewise-constant field).
    initial_equilibrium : how the initial state meets the initial c: "drained" (default: c is
        the state's, the displacement the one in equilibrium with it) or "undrained" (c is the
        ions placed in the undeformed body, which takes its equilibrium at once with each
        point's content kept: the undrained response from the reference state, so c changes
        where the body swells; at finite strain in plane strain the one start a free corner
        beyond RT c ≈ μ allows, see :mod:`hydrolab.problem.finite_plane`).
    plane : None in 1D (uniaxial strain); "strain" (default), "stress" or "axisymmetric"
        in 2D (x the radius r ≥ 0, y the axis z; see :mod:`hydrolab.problem.axis`).
    body_force : :class:`Field` of the body force f of Eq. (19), ``fn(points, t)`` ->
        (n,) in 1D or (n, 2) in N/m³; or None.
    source : :class:`Field` of an ion source in mol/(m³ s) added to the right of (20) (not in
        the paper; used by manufactured solutions); or None.
    integration : "full" or "selective" (the volumetric part λ (tr ε)² of K_s with the
        reduced rule, the cure for volumetric locking of Q4/Q9 as ν → 1/2).
    plates : tuple of :class:`~hydrolab.problem.conditions.RigidPlate`: faces whose normal
        displacement is one unknown carrying a given resultant force (Mandel's problem).
    pressures : tuple of :class:`~hydrolab.problem.conditions.Pressure`: normal pressures on
        named facet sets of a 2D mesh, along each facet's outward normal (Cryer's sphere).
    membranes : tuple of :class:`~hydrolab.problem.conditions.Membrane`: semi-permeable skins
        on named facet sets, an outward flux h (c − c_bath) (a gel behind a skin).
    rollers, drained : shorthands (:mod:`hydrolab.problem.shorthand`), a side's name or a
        sequence of them: zero normal displacement, c = 0; appended to ``dirichlet``.
        ``plates`` may likewise be a mapping {side: force} of frictionless plates along each
        side's normal.
    model : "linear" (the paper's, default), "log-small-strain" (the logarithmic chemical
        potential kept, rung 1 of the model ladder) or "finite-strain" (rung 2: a 1D layer, plane
        strain or a body of revolution); the
        nonlinear rungs are solved by Newton's method: see :mod:`hydrolab.problem.ladder`.

    The problem is validated when built: cells that do not fit the element, unknown fields
    or boundaries, a dof given two values, rigid motions left free, and the "printed"
    convention where this scene's discrete storage is not positive are refused.
    """

    mesh: Mesh
    element: Element | None = None
    material: Material | None = None
    dirichlet: tuple = ()
    tractions: tuple = ()
    fluxes: tuple = ()
    initial_c: InitialC = 0.0
    plane: str | None = None
    body_force: Field | None = None
    source: Field | None = None
    integration: str = "full"
    model: str = "linear"
    initial_equilibrium: str = "drained"
    plates: tuple = ()
    pressures: tuple = ()
    membranes: tuple = ()
    rollers: InitVar[tuple] = ()
    drained: InitVar[tuple] = ()

    def __post_init__(self, rollers=(), drained=()):
        if self.element is None:                      # the mesh names its cells' element
            object.__setattr__(self, "element", get_element(self.mesh.element, self.mesh.dim))
        if self.material is None:
            object.__setattr__(self, "material", Material())
        check_model(self.model, self.mesh.dim)
        if self.initial_equilibrium not in INITIAL_EQUILIBRIA:
            raise InputError(f"initial_equilibrium = {self.initial_equilibrium!r} is out of range: "
                             f"allowed one of {INITIAL_EQUILIBRIA}")
        if self.mesh.dim == 1 and self.plane is not None:
            raise InputError(f"plane = {self.plane!r} is out of range for a 1D mesh (a line "
                             "mesh is a laterally confined layer: uniaxial strain): allowed "
                             "None; use a 2D mesh for plane strain, plane stress or a body of "
                             "revolution")
        object.__setattr__(self, "plane", None if self.mesh.dim == 1 else (self.plane or "strain"))
        object.__setattr__(self, "dirichlet", tuple(self.dirichlet)
                           + shorthand_dirichlet(self.mesh, rollers, drained))
        object.__setattr__(self, "plates", as_plates(self.mesh, self.plates))
        object.__setattr__(self, "pressures", tuple(self.pressures))
        case_for(self.mesh.dim, self.plane)
        check_model(self.model, self.mesh.dim, self.plane, self.integration)
        self._check_integration()
        self._check_conditions()
        check_axis(self)
        check_plates(self.plates, self.dirichlet, self.tractions, self.mesh.boundaries,
                     self.mesh.dim)
        self.dirichlet_dofs                 # built once here: two values on one dof are refused
        self._check_rigid_motion()
        self._check_physical()
        check_well_posed(self)

    @property
    def all_dirichlet(self) -> tuple:
        """The Dirichlet conditions given and those bonded plates add."""
        return self.dirichlet + tuple(d for pl in self.plates for d in pl.implied(self.mesh.dim))

    @property
    def case(self):
        """The constitutive case (:class:`~hydrolab.model.Case`)."""
        return case_for(self.mesh.dim, self.plane)

    @cached_property
    def dirichlet_dofs(self) -> DirichletDofs:
        """The prescribed dofs of every Dirichlet condition (plates' bonds included), each
        once, and their values at any time (the one record the system and the solvers use)."""
        return DirichletDofs(self.all_dirichlet, self.mesh.boundaries, self.mesh.nodes,
                             dof_map(self.mesh.dim, self.mesh.n_nodes))

    @cached_property
    def terms(self):
        """The named terms of the model on the problem's sparsity plan, assembled once
        (:func:`~hydrolab.problem.forms.assemble_terms`)."""
        return assemble_terms(self)

    @cached_property
    def blocks(self):
        """K_s, K_c, M, the consistent X and β: the consistent :class:`System`, its blocks
        sliced from :attr:`terms` when first asked for."""
        return System(self)

    def _check_integration(self) -> None:
        if self.integration not in INTEGRATIONS:
            raise InputError(f"integration = {self.integration!r} is out of range: allowed "
                             f"one of {INTEGRATIONS}")
        if self.integration == "selective" and self.element.reference != "quad":
            raise InputError(f"integration = 'selective' is out of range for element "
                             f"{self.element.name}: allowed for q4 and q9")

    def _check_conditions(self) -> None:
        """Refuse, before any assembly: cells that do not fit the element, fields the mesh's
        dimension does not have, unknown boundary names, tractions with the wrong number of
        components."""
        mesh, el, dim = self.mesh, self.element, self.mesh.dim
        if el.dim != dim or mesh.cells.shape[1] != el.nen:
            raise InputError(f"element = {el.name!r} ({el.dim}D, {el.nen} nodes) does not fit "
                             f"the mesh's {dim}D cells of {mesh.cells.shape[1]} nodes")
        check_cells(mesh, el)
        fields = (*displacement_fields(dim), "c")
        for d in self.dirichlet:
            if d.field not in fields:
                raise InputError(f"field = {d.field!r} is out of range: allowed one of {fields}")
        checks = [(d, mesh.boundaries) for d in self.dirichlet]
        checks += [(q, mesh.facets) for q in (*self.tractions, *self.fluxes, *self.pressures,
                                              *self.membranes)]
        if self.pressures and dim != 2:
            raise InputError(f"pressures: given on a {dim}D mesh; allowed on 2D meshes (in 1D "
                             "a traction is the normal stress)")
        for bc, names in checks:
            if bc.boundary not in names:
                raise InputError(f"boundary = {bc.boundary!r} is out of range: allowed one of "
                                 f"{sorted(names)}")
        for tr in self.tractions:
            if len(tr.components()) != dim:
                raise InputError(f"traction on {tr.boundary!r}: {len(tr.components())} "
                                 f"component(s) given, allowed {dim}")

    def _check_physical(self) -> None:
        """Refuse volume loads that are not :class:`Field`, a total concentration c0 + c
        below zero prescribed or given initially, and a traction and a displacement on the
        same component of the same boundary (each names both parties)."""
        for name in ("body_force", "source"):
            value = getattr(self, name)
            if value is not None and not isinstance(value, Field):
                raise InputError(f"{name} = {value!r} is out of range: allowed None or a "
                                 "Field(fn) with fn(points, t)")
        c0 = self.material.c0
        for k, d in enumerate(self.dirichlet):
            low = bounds(d.value)
            if d.field == "c" and low is not None and low[0] < -c0:
                raise InputError(f"dirichlet[{k}] (c on {d.boundary!r}) prescribes c = {low[0]:.6g} "
                                 f"mol/m³, so c0 + c = {low[0] + c0:.6g} < 0 (c0 = {c0:.6g}); "
                                 "allowed c >= -c0")
        for v in _given_values(self.initial_c):
            if float(v) < -c0:
                raise InputError(f"initial_c = {float(v):.6g} mol/m³ is out of range: allowed "
                                 f">= -c0 = {-c0:.6g} (c0 + c is the total concentration)")
        self._check_traction_against_displacement()

    def _check_traction_against_displacement(self) -> None:
        """Refuse a nonzero traction component whose nodes are all prescribed in that
        component (by any displacement conditions, under any names): the load would go
        into the reaction and do nothing."""
        names, bnd = ("x", "y"), self.mesh.boundaries
        for i, tr in enumerate(self.tractions):
            loaded = bnd[tr.boundary]
            for comp, value in enumerate(tr.components()):
                if bounds(value) == (0.0, 0.0):
                    continue                           # a zero traction is no load
                held = [(j, d) for j, d in enumerate(self.dirichlet)
                        if d.field != "c" and COMPONENT[d.field] == comp
                        and np.isin(bnd[d.boundary], loaded).any()]
                nodes = np.concatenate([bnd[d.boundary] for _, d in held]) if held else []
                if held and np.isin(loaded, nodes).all():
                    which = ", ".join(f"dirichlet[{j}] ({d.field} on {d.boundary!r})" for j, d in held)
                    raise InputError(f"traction[{i}] (t_{names[comp]} on {tr.boundary!r}) acts only on "
                                     f"nodes whose {names[comp]}-displacement {which} prescribe(s); "
                                     "allowed a traction or a displacement there, not both")

    def rigid_motions(self) -> np.ndarray:
        """The rigid motions of the mesh sampled at its nodes, (n_modes, n_nodes, dim): the
        translation in 1D; the two translations and the rotation (−y, x) in 2D; the
        translation along the axis in axisymmetry (u_r = const strains the hoop)."""
        xy = self.mesh.nodes - self.mesh.nodes.mean(axis=0)
        xy = xy / max(np.abs(xy).max(), 1e-300)
        one, zero = np.ones(self.mesh.n_nodes), np.zeros(self.mesh.n_nodes)
        if self.mesh.dim == 1:
            return one[None, :, None]
        if self.case.axisymmetric:                   # a body of revolution: only along z
            return np.column_stack([zero, one])[None]
        return np.stack([np.column_stack([one, zero]), np.column_stack([zero, one]),
                         np.column_stack([-xy[:, 1], xy[:, 0]])])

    def fixed_displacement_dofs(self) -> np.ndarray:
        """Indices into u (dim·n_nodes) of the prescribed displacement dofs (sorted, once)."""
        ids = [self.mesh.dim * self.mesh.boundaries[d.boundary] + COMPONENT[d.field]
               for d in self.all_dirichlet if d.field != "c"]
        return np.unique(np.concatenate(ids)) if ids else np.zeros(0, dtype=int)

    def _check_rigid_motion(self) -> None:
        """Refuse displacement conditions that leave a rigid motion free (K_s singular): the
        rigid motions restricted to the fixed dofs must be independent."""
        modes = self.rigid_motions().reshape(self.rigid_motions().shape[0], -1)
        fixed = self.fixed_displacement_dofs()
        rank = np.linalg.matrix_rank(modes[:, fixed].T, tol=1e-9) if fixed.size else 0
        names = ("the translation" if self.mesh.dim == 1 else "z translation" if
                 self.case.axisymmetric else "x and y translation, rotation")
        if rank < modes.shape[0]:
            raise InputError(f"dirichlet: the displacement conditions fix {rank} of the "
                             f"{modes.shape[0]} rigid motions ({names}), so u is not "
                             "determined; allowed: displacement conditions that fix all")

    def initial_concentration(self) -> np.ndarray:
        """Initial c at the nodes, (n_nodes,) in mol/m³ (before Dirichlet values apply): a
        copy of the field, computed once per problem (a projection integrates on sub-cells)."""
        return self._initial_nodal.copy()

    @cached_property
    def _initial_nodal(self) -> np.ndarray:
        xy = self.mesh.nodes
        if isinstance(self.initial_c, dict):
            return self._from_regions(self.initial_c)
        if isinstance(self.initial_c, Projected):
            return project(self.initial_c.fn, self.element, self.mesh, self.initial_c.subdivisions,
                           self.case.axisymmetric)
        if callable(self.initial_c):
            at = xy[:, 0] if self.mesh.dim == 1 else xy
            return np.asarray(self.initial_c(at), dtype=float) * np.ones(xy.shape[0])
        return np.full(xy.shape[0], float(self.initial_c))

    def _from_regions(self, values: dict) -> np.ndarray:
        mesh = self.mesh
        per_cell = np.zeros(mesh.n_el)
        for name, value in values.items():
            if name not in mesh.regions:
                raise InputError(f"initial_c: region {name!r} out of range: allowed one of "
                                 f"{sorted(mesh.regions)}")
            per_cell[mesh.regions[name]] = value
        size = geometry(self.element, mesh.nodes[mesh.cells],
                        axisymmetric=self.case.axisymmetric).wdet.sum(axis=1)
        num, den = np.zeros(mesh.n_nodes), np.zeros(mesh.n_nodes)
        np.add.at(num, mesh.cells, (size * per_cell)[:, None])
        np.add.at(den, mesh.cells, size[:, None])
        return num / den
