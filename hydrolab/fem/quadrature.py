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


def gauss_quad(n_points: int) -> tuple[np.ndarray, np.ndarray]:
    """Tensor Gauss rule on [−1, 1]²: points (n², 2) and weights (n²,), exact to degree 2n − 1
    in each variable."""
    x, w = gauss_line(n_points)
    xx, yy = np.meshgrid(x, x, indexing="ij")
    return np.column_stack([xx.ravel(), yy.ravel()]), np.outer(w, w).ravel()


def gauss_triangle(degree: int) -> tuple[np.ndarray, np.ndarray]:
    """Collapsed (Duffy) Gauss rule on the triangle ξ, η ≥ 0, ξ + η ≤ 1, exact to ``degree``.

    ξ = s, η = t(1 − s) maps the unit square onto the triangle with Jacobian 1 − s; a
    polynomial of degree p becomes of degree ≤ p + 1 in s and ≤ p in t, so n Gauss points
    per direction with 2n − 1 ≥ p + 1 integrate it exactly (Stroud, *Approximate Calculation
    of Multiple Integrals*, 1971, §2.7).

    >>> pts, w = gauss_triangle(2)
    >>> round(float(w.sum()), 15), round(float(np.sum(w * pts[:, 0] * pts[:, 1])), 15)
    (0.5, 0.041666666666667)
    """
    if not (isinstance(degree, int) and degree >= 0):
        raise ValueError(f"degree = {degree!r} is out of range: allowed an integer >= 0")
    n = max(1, -(-(degree + 2) // 2))
    x, w = gauss_line(n)
    s, ws = (x + 1) / 2, w / 2
    ss, tt = np.meshgrid(s, s, indexing="ij")
    weights = np.outer(ws * (1 - s), ws).ravel()
    return np.column_stack([ss.ravel(), (tt * (1 - ss)).ravel()]), weights
