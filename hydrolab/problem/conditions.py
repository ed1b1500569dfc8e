"""Boundary conditions on named boundaries: prescribed values (Dirichlet), tractions on the
total stress, ion fluxes and semi-permeable membranes (a flux h (c − c_bath)).

Values are SI: displacement (m), concentration increment (mol/m³), traction σ·n (Pa),
outward ion flux q̄ = J·n (mol/(m² s)); each a number, a time function or a :class:`Field`.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .timefunctions import Field, as_time_function, evaluate
from ..errors import InputError

#: the fields a condition can prescribe: "u" (1D, = "ux"), "ux", "uy", and "c"
FIELDS = ("u", "ux", "uy", "c")
COMPONENT = {"u": 0, "ux": 0, "uy": 1}


def displacement_fields(dim: int) -> tuple[str, ...]:
    """The displacement fields of a ``dim``-dimensional mesh: ("u",) in 1D, ("ux", "uy") in
    2D (the one place the names depend on the dimension)."""
    return ("u",) if dim == 1 else ("ux", "uy")


@dataclass(frozen=True)
class Dirichlet:
    """Prescribed ``field`` ("u", "ux", "uy" or "c") on the nodes of ``boundary``."""

    field: str
    boundary: str
    value: object

    def __post_init__(self):
        if self.field not in FIELDS:
            raise InputError(f"field = {self.field!r} is out of range: allowed one of {FIELDS}")
        object.__setattr__(self, "value", as_time_function(self.value))


@dataclass(frozen=True)
class Traction:
    """Traction t̄ = σ·n on the total stress (Pa) at the facets of ``boundary``, Eq. (26):
    one value in 1D, a pair (t_x, t_y) in 2D."""

    boundary: str
    value: object

    def components(self) -> tuple:
        v = self.value if isinstance(self.value, (tuple, list)) else (self.value,)
        return tuple(as_time_function(c) for c in v)


@dataclass(frozen=True)
class Pressure:
    """A normal pressure p (Pa) on the facets of ``boundary`` of a 2D mesh: the total
    traction σ·n = −p n, n the outward unit normal of each facet (p > 0 presses on the
    body); a number, a time function or a function of t."""

    boundary: str
    value: object

    def __post_init__(self):
        object.__setattr__(self, "value", as_time_function(self.value))


@dataclass(frozen=True)
class Flux:
    """Outward ion flux q̄ = J·n (mol/(m² s)) at the facets of ``boundary``; Eq. (35) gives
    F_c = −∫ N q̄."""

    boundary: str
    value: object

    def __post_init__(self):
        object.__setattr__(self, "value", as_time_function(self.value))


@dataclass(frozen=True)
class Membrane:
    """A semi-permeable skin between the facets of ``boundary`` and a bath: the outward ion
    flux J·n = h (c − c_bath), h the skin's permeance (m/s, finite, > 0) and ``c_bath`` the
    bath's concentration increment (mol/m³: a number, a time function, a function of t or a
    :class:`Field`).  In the weak form (20) it is one facet form, −∫ N J·n = −∫ h N Nᵀ c +
    ∫ h N c_bath: the first joins K_c (the facet form "membrane" of ``hydrolab.problem.forms``), the
    second F_c.  The Biot number h L / D compares the skin with the body: h → ∞ is a
    prescribed c = c_bath, h → 0 an impermeable face."""

    boundary: str
    h: float
    c_bath: object = 0.0

    def __post_init__(self):
        h = self.h
        if not (isinstance(h, (int, float, np.floating)) and not isinstance(h, bool)
                and np.isfinite(h) and h > 0):
            raise InputError(f"membrane h = {h!r} is out of range: allowed a finite number > 0 "
                             "(m/s; the Biot number h L / D sets how open the skin is)")
        object.__setattr__(self, "h", float(h))
        object.__setattr__(self, "c_bath", as_time_function(self.c_bath))


@dataclass(frozen=True)
class RigidPlate:
    """A rigid plate pressed on ``boundary``: the ``field`` displacement ("u" in 1D, "ux" or
    "uy" in 2D, the plate's normal) of all the boundary's nodes is one unknown, the plate's
    displacement, and the plate carries the resultant ``force`` along that axis (a number, a
    time function or a function of t): the total of the traction the plate exerts on the
    body, in N per metre of thickness in plane strain or stress, in N in axisymmetry (the
    whole ring), in Pa in 1D.  Negative presses a plate on the body's top (+y) face.

    ``frictionless`` (default): the plate exerts no shear, the tangential displacement is
    free (zero shear traction, the natural condition); ``False`` bonds it: the tangential
    displacement of the boundary's nodes is held at zero.  The boundary should be a face
    normal to the plate's axis.
    """

    boundary: str
    field: str
    force: object = 0.0
    frictionless: bool = True

    def __post_init__(self):
        if self.field not in COMPONENT:
            raise InputError(f"plate field = {self.field!r} is out of range: allowed one of "
                             f"{tuple(COMPONENT)} (the plate's normal displacement)")
        if not isinstance(self.frictionless, bool):
            raise InputError(f"plate frictionless = {self.frictionless!r} is out of range: "
                             "allowed True or False")
        object.__setattr__(self, "force", as_time_function(self.force))
        if isinstance(self.force, Field):
            raise InputError("plate force: a Field is out of range: allowed a number, a time "
                             "function or a function of t (a resultant has no position)")

    def implied(self, dim: int) -> tuple:
        """The Dirichlet conditions a bonded plate adds (none if frictionless or in 1D)."""
        if self.frictionless or dim == 1:
            return ()
        other = {"ux": "uy", "uy": "ux"}[self.field]
        return (Dirichlet(other, self.boundary, 0.0),)


def plate(boundary: str, field: str, force=0.0, frictionless: bool = True) -> RigidPlate:
    """A :class:`RigidPlate` on ``boundary`` moving along ``field`` and carrying ``force``."""
    return RigidPlate(boundary, field, force, frictionless)


def traction(boundary: str, tx=0.0, ty=0.0) -> Traction:
    """Traction (t_x, t_y) in Pa on ``boundary`` of a 2D mesh; numbers or time functions."""
    return Traction(boundary, (tx, ty))


def flux(boundary: str, q) -> Flux:
    """Outward ion flux q̄ = J·n in mol/(m² s) on ``boundary``."""
    return Flux(boundary, q)


def rollers(*boundaries: str) -> tuple:
    """Symmetry planes: zero normal displacement on the named sides of a rectangle."""
    normal = {"left": "ux", "right": "ux", "bottom": "uy", "top": "uy"}
    bad = [b for b in boundaries if b not in normal]
    if bad:
        raise InputError(f"boundaries {bad} out of range: allowed {sorted(normal)}")
    return tuple(Dirichlet(normal[b], b, 0.0) for b in boundaries)


def drained(*boundaries: str, value=0.0) -> tuple:
    """Drained faces: the concentration increment held at ``value`` (mol/m³, default 0: the
    bath at the reference concentration) on each named boundary."""
    return tuple(Dirichlet("c", b, value) for b in boundaries)


def dof_map(dim: int, n_nodes: int):
    """``dof(field, nodes)`` -> indices into y = [u (dim·n_nodes, interleaved), c (n_nodes)]."""
    def dof(field: str, nodes: np.ndarray) -> np.ndarray:
        if field == "c":
            return dim * n_nodes + nodes
        return dim * nodes + COMPONENT[field]
    return dof


class DirichletDofs:
    """The dofs that a tuple of :class:`Dirichlet` conditions prescribes, each counted once.

    ``dof_of(field, nodes)`` maps a field name and node indices (n,) to indices into the
    unknown vector (n,).  One rule for every dimension: a dof prescribed by two conditions
    must receive the same value from both.  Two different time functions on one dof are
    refused here, before any work; conditions given by a :class:`Field` are compared when
    evaluated (:meth:`values`), and a disagreement is refused there, naming both conditions.
    """

    def __init__(self, dirichlet, boundaries: dict, points: np.ndarray, dof_of):
        self._conditions = tuple(dirichlet)
        self._nodes = [np.asarray(boundaries[d.boundary], dtype=int) for d in self._conditions]
        self._points = points
        ids = [np.asarray(dof_of(d.field, n), dtype=int) for d, n in zip(self._conditions, self._nodes)]
        every = np.concatenate(ids) if ids else np.zeros(0, dtype=int)
        self._owner = np.repeat(np.arange(len(ids)), [i.size for i in ids])
        self.ids, first, self._where = np.unique(every, return_index=True, return_inverse=True)
        again = np.flatnonzero(first[self._where] != np.arange(every.size))   # repeats of a dof
        self._repeat, self._first = again, first[self._where[again]]
        self._check_time_functions()
        self._fields = any(isinstance(d.value, Field) for d in self._conditions)
        self._by_id = self._owner[first] if every.size else np.zeros(0, dtype=int)

    def _describe(self, k: int) -> str:
        d = self._conditions[k]
        return f"dirichlet[{k}] ({d.field} on {d.boundary!r})"

    def _refuse(self, a: int, b: int, node: int, detail: str) -> None:
        raise InputError(f"{self._describe(a)} and {self._describe(b)} prescribe different "
                         f"values on the same dof (node {node}{detail}); allowed: each dof "
                         "prescribed once, or twice with the same value")

    def _node(self, position: int) -> int:
        return int(np.concatenate(self._nodes)[position])

    def _check_time_functions(self) -> None:
        for pos, first in zip(self._repeat, self._first):
            a, b = self._owner[first], self._owner[pos]
            va, vb = self._conditions[a].value, self._conditions[b].value
            if not (isinstance(va, Field) or isinstance(vb, Field)) and va != vb:
                self._refuse(a, b, self._node(pos), "")

    def values(self, t: float) -> np.ndarray:
        """Prescribed values at time t (s), (n_fixed,), in the order of :attr:`ids`."""
        if not self._fields:          # time functions only: agreement was checked at build
            return np.array([float(d.value(t)) for d in self._conditions] + [0.0])[self._by_id]
        parts = [evaluate(d.value, self._points[n], t) for d, n in zip(self._conditions, self._nodes)]
        every = np.concatenate(parts) if parts else np.zeros(0)
        a, b = every[self._first], every[self._repeat]
        bad = np.abs(a - b) > 1e-12 * np.maximum(np.abs(a), np.abs(b))
        if bad.any():
            k = int(np.argmax(bad))
            pos = self._repeat[k]
            self._refuse(self._owner[self._first[k]], self._owner[pos], self._node(pos),
                         f": {a[k]:.6g} and {b[k]:.6g} at t = {t:.6g} s")
        out = np.empty(self.ids.size)
        out[self._where] = every            # repeats carry the same value
        return out
