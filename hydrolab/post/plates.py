"""What rigid plates do: each plate's displacement and the resultant it exerts on the body."""
from __future__ import annotations

import numpy as np

from .conserved import internal_forces


def plate_displacements(system, u: np.ndarray) -> np.ndarray:
    """Each plate's normal displacement (n_plates,) in m, from u (n_nodes,) or (n_nodes,
    dim): the one value its nodes share."""
    u = np.ravel(u)
    return np.array([u[group[0]] for group in system.ties()])


def plate_forces(system, u: np.ndarray, c: np.ndarray, t: float) -> np.ndarray:
    """The resultant (n_plates,) each plate exerts on the body along its axis, from the state
    itself: the internal forces K_s u + χRTβ M c of (31) summed over the plate's nodes, less
    the other loads on them (N per m of thickness in plane strain or stress, N in
    axisymmetry, Pa in 1D).  It equals the prescribed force when (31) holds: an
    equilibrium check, not an echo of the input."""
    f_s, _ = system.loads(t)
    internal = internal_forces(system, u, c)
    out = []
    for group, pl in zip(system.ties(), system.problem.plates):
        other = f_s[group].sum() - pl.force(t)             # tractions, body force on its nodes
        out.append(internal[group].sum() - other)
    return np.array(out)


__all__ = ["plate_displacements", "plate_forces"]
