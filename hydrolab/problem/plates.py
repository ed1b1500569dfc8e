"""Checks of rigid plates (:class:`~hydrolab.problem.conditions.RigidPlate`) against the
other conditions of a problem, made before any assembly."""
from __future__ import annotations

import numpy as np

from .conditions import COMPONENT, RigidPlate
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
    the mesh does not have, sharing nodes with another plate, on nodes whose normal
    displacement a Dirichlet condition prescribes, or with a traction along their axis on
    their boundary (each message names the parties)."""
    fields = ("u",) if dim == 1 else ("ux", "uy")
    seen = np.zeros(0, dtype=int)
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
        if np.isin(nodes, seen).any():
            raise InputError(f"plates[{k}] on {pl.boundary!r} shares nodes with another plate; "
                             "allowed: plates on disjoint boundaries")
        seen = np.concatenate([seen, nodes])
        _check_against_dirichlet(k, pl, nodes, dirichlet, boundaries)
        _check_against_tractions(k, pl, tractions)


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
