"""Checks of rigid plates (:class:`~hydrolab.problem.conditions.RigidPlate`) against the
other conditions of a problem, made before any assembly."""
from __future__ import annotations

import numpy as np

from .conditions import COMPONENT, RigidPlate, displacement_fields
from .timefunctions import bounds
from ..errors import InputError


def plate_dofs(problem) -> list[np.ndarray]:
    """Per rigid plate of ``problem``, the sorted indices into y of its nodes' normal dofs:
    the group that shares one unknown."""
    mesh, dim = problem.mesh, problem.mesh.dim
    return [np.sort(dim * mesh.boundaries[pl.boundary] + COMPONENT[pl.field])
            for pl in problem.plates]


def check_plates(plates, dirichlet, tractions, boundaries: dict, dim: int) -> None:
    """Refuse plates that are not :class:`RigidPlate`, on unknown boundaries, along a field
    the mesh does not have, sharing nodes with another plate (unless both are frictionless
    and along different axes), on nodes whose normal
    displacement a Dirichlet condition prescribes, or with a traction along their axis on
    their boundary (each message names the parties)."""
    fields = displacement_fields(dim)
    seen = []                                        # (plate, its nodes) so far
    for k, pl in enumerate(plates):
        if not isinstance(pl, RigidPlate):
            raise InputError(f"plates[{k}] = {pl!r} is out of range: allowed a RigidPlate")
        if pl.boundary not in boundaries:
            raise InputError(f"plates[{k}]: boundary = {pl.boundary!r} is out of range: allowed "
                             f"one of {sorted(boundaries)}")
        if pl.field not in fields:
            raise InputError(f"plates[{k}]: field = {pl.field!r} is out of range for a {dim}D "
                             f"mesh: allowed one of {fields}")
        nodes = np.asarray(boundaries[pl.boundary])
        for j, (other, taken) in enumerate(seen):
            if np.isin(nodes, taken).any() and not _may_share(pl, other):
                raise InputError(f"plates[{k}] ({pl.field} on {pl.boundary!r}) shares nodes with "
                                 f"plates[{j}] ({other.field} on {other.boundary!r}); allowed: "
                                 "disjoint boundaries, or frictionless plates along different "
                                 "axes (a biaxial test: the shared node carries both ties)")
        seen.append((pl, nodes))
        _check_against_dirichlet(k, pl, nodes, dirichlet, boundaries)
        _check_against_tractions(k, pl, tractions)


def _may_share(a, b) -> bool:
    """Two plates may share nodes when each ties its own displacement component there and
    neither holds the other's (a bonded plate fixes its tangential one)."""
    return a.field != b.field and a.frictionless and b.frictionless


def _check_against_dirichlet(k: int, pl, nodes, dirichlet, boundaries) -> None:
    for j, d in enumerate(dirichlet):
        if d.field != "c" and COMPONENT[d.field] == COMPONENT[pl.field]:
            if np.isin(boundaries[d.boundary], nodes).any():
                raise InputError(f"plates[{k}] ({pl.field} on {pl.boundary!r}) and dirichlet[{j}] "
                                 f"({d.field} on {d.boundary!r}) both set the plate's displacement "
                                 "on shared nodes; allowed: a plate (force given) or a prescribed "
                                 "displacement there, not both")


def _check_against_tractions(k: int, pl, tractions) -> None:
    for j, tr in enumerate(tractions):
        value = tr.components()[COMPONENT[pl.field]]
        if tr.boundary == pl.boundary and bounds(value) != (0.0, 0.0):
            raise InputError(f"plates[{k}] ({pl.field} on {pl.boundary!r}) and traction[{j}] load "
                             "the same face along the plate's axis; allowed: the plate's force "
                             "alone (give the load as the plate's resultant)")


__all__ = ["check_plates", "plate_dofs"]
