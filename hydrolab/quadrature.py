"""Gauss–Legendre rules on the reference interval [−1, 1]."""
from __future__ import annotations

import numpy as np


def gauss_line(n_points: int) -> tuple[np.ndarray, np.ndarray]:
    """Points (n,) and weights (n,) of the n-point Gauss rule, exact to degree 2n − 1.

    >>> xi, w = gauss_line(2)
    >>> float(w.sum()), float(np.sum(w * xi**3))
    (2.0, 0.0)
    """
    if not (isinstance(n_points, int) and n_points >= 1):
        raise ValueError(f"n_points = {n_points!r} is out of range: allowed an integer >= 1")
    return np.polynomial.legendre.leggauss(n_points)
