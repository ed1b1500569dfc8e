"""The keyword shorthands of :class:`~hydrolab.problem.Problem`: sides named, their
conditions found from the mesh.  ``rollers=("left", "bottom")`` holds each side's normal
displacement at zero, ``drained="right"`` holds c = 0 there (the bath at the reference
concentration), ``plates={"top": force}`` puts a frictionless rigid plate on each side, moving
along the side's normal.  Each is the same condition object the long form builds
(:class:`Dirichlet`, :class:`RigidPlate`): one statement, two spellings."""
from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ..errors import InputError
from .conditions import Dirichlet, RigidPlate


def side_names(given, name: str) -> tuple[str, ...]:
    """``given`` as a tuple of side names: one string, or a sequence of strings."""
    names = (given,) if isinstance(given, str) else tuple(given)
    bad = [b for b in names if not isinstance(b, str)]
    if bad:
        raise InputError(f"{name} = {given!r} is out of range: allowed a side's name or a "
                         "sequence of names")
    return names


def known_side(mesh, side: str, name: str) -> str:
    """``side`` if ``mesh`` names it, else an error naming the keyword and the sides."""
    if side not in mesh.boundaries:
        raise InputError(f"{name}: side {side!r} is out of range: allowed one of "
                         f"{sorted(mesh.boundaries)}")
    return side


def normal_field(mesh, side: str, name: str) -> str:
    """The displacement field normal to ``side`` of ``mesh``: "u" in 1D; "ux" on a side of
    constant x, "uy" on one of constant y in 2D (relative spread below 1e-12)."""
    known_side(mesh, side, name)
    if mesh.dim == 1:
        return "u"
    xy = mesh.nodes[np.asarray(mesh.boundaries[side], dtype=int)]
    size = max(np.ptp(mesh.nodes, axis=0).max(), 1e-300)
    flat = [f for f, spread in zip(("ux", "uy"), np.ptp(xy, axis=0)) if spread <= 1e-12 * size]
    if len(flat) != 1:
        raise InputError(f"{name}: side {side!r} is not a straight side normal to x or to y, so "
                         "its normal displacement is not one field; allowed such sides (state "
                         "the condition in full: Dirichlet(field, side, value) or "
                         "plate(side, field, force))")
    return flat[0]


def shorthand_dirichlet(mesh, rollers, drained) -> tuple:
    """The Dirichlet conditions of ``rollers=`` and ``drained=`` (zero normal displacement;
    c = 0), in that order."""
    held = tuple(Dirichlet(normal_field(mesh, b, "rollers"), b, 0.0)
                 for b in side_names(rollers, "rollers"))
    return held + tuple(Dirichlet("c", known_side(mesh, b, "drained"), 0.0)
                        for b in side_names(drained, "drained"))


def as_plates(mesh, plates) -> tuple:
    """``plates`` as a tuple of :class:`RigidPlate`: a sequence of plates as given, or a
    mapping {side: force} of frictionless plates along each side's normal."""
    if isinstance(plates, Mapping):
        return tuple(RigidPlate(b, normal_field(mesh, b, "plates"), force)
                     for b, force in plates.items())
    return tuple(plates)
