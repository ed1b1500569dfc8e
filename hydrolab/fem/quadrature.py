"""Gauss–Legendre rules on the reference interval [−1, 1]."""
from __future__ import annotations

from functools import lru_cache

import numpy as np
from ..errors import InputError


def gauss_line(n_points: int) -> tuple[np.ndarray, np.ndarray]:
    """Points (n,) and weights (n,) of the n-point Gauss rule, exact to degree 2n − 1.

    >>> xi, w = gauss_line(2)
    >>> float(w.sum()), float(np.sum(w * xi**3))
    (2.0, 0.0)
    """
    if not (isinstance(n_points, int) and n_points >= 1):
        raise InputError(f"n_points = {n_points!r} is out of range: allowed an integer >= 1")
    xi, w = _leggauss(n_points)
    return xi.copy(), w.copy()


@lru_cache(maxsize=64)
def _leggauss(n_points: int) -> tuple[np.ndarray, np.ndarray]:
    """NumPy's Gauss–Legendre rule, computed once per number of points (an eigenvalue
    problem: it costs more than assembling a small mesh)."""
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
        raise InputError(f"degree = {degree!r} is out of range: allowed an integer >= 0")
    n = max(1, -(-(degree + 2) // 2))
    x, w = gauss_line(n)
    s, ws = (x + 1) / 2, w / 2
    ss, tt = np.meshgrid(s, s, indexing="ij")
    weights = np.outer(ws * (1 - s), ws).ravel()
    return np.column_stack([ss.ravel(), (tt * (1 - ss)).ravel()]), weights


def subdivided(reference: str, points: np.ndarray, weights: np.ndarray,
               n: int) -> tuple[np.ndarray, np.ndarray]:
    """The rule (points (nq, dim), weights (nq,)) on a "line", "quad" or "triangle" reference
    element applied on each of its n^dim congruent sub-elements: a composite rule for
    integrands that are only piecewise smooth (an indicator of a box), whose error then falls
    as the sub-elements shrink.

    >>> pts, w = subdivided("triangle", *gauss_triangle(1), 3)
    >>> pts.shape[0], round(float(w.sum()), 15), round(float(np.sum(w * pts[:, 0])), 15)
    (36, 0.5, 0.166666666666667)
    """
    if not (isinstance(n, (int, np.integer)) and n >= 1):
        raise InputError(f"subdivisions = {n!r} is out of range: allowed an integer >= 1")
    if reference in ("line", "quad"):
        dim = points.shape[1]
        corners = np.stack(np.meshgrid(*[-1 + 2 * np.arange(n) / n] * dim, indexing="ij"), -1)
        corners = corners.reshape(-1, dim)                          # low corner of each
        local = (points + 1) / n                                    # [0, 2/n]^dim
        pts = (corners[:, None, :] + local[None]).reshape(-1, dim)
        return pts, np.tile(weights / n**dim, corners.shape[0])
    if reference == "triangle":
        i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
        up = np.column_stack([i.ravel(), j.ravel()])[(i + j).ravel() < n]
        down = np.column_stack([i.ravel(), j.ravel()])[(i + j).ravel() < n - 1] + 1
        pts = np.concatenate([(up[:, None, :] + points[None]) / n,      # (i, j) + p
                              (down[:, None, :] - points[None]) / n])   # (i+1, j+1) − p
        return pts.reshape(-1, 2), np.tile(weights / n**2, up.shape[0] + down.shape[0])
    raise InputError(f"reference = {reference!r} is out of range: allowed 'line', 'quad', "
                     "'triangle'")
