"""t6: the quadratic triangle (corners, then the midpoints of edges 0–1, 1–2, 2–0).

Lumping is not admissible: the row sums of its mass matrix vanish at the corners."""
import math

from . import generated_plane as g
from .element import Element

#: reference node coordinates, in local order (the sympy derivation reads them from here)
NODES = ((0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (0.5, 0.0), (0.5, 0.5), (0.0, 0.5))
#: local nodes of each edge (end, end, middle), counter-clockwise
EDGES = ((0, 1, 3), (1, 2, 4), (2, 0, 5))

#: the polynomial space: exponents (i, j) of ξ^i η^j
MONOMIALS = ((0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2))

ELEMENT = Element(name="t6", dim=2, order=2, reference="triangle", nodes=NODES,
                  shape=lambda p: g.t6_shape(p[:, 0], p[:, 1]),
                  dshape=lambda p: g.t6_dshape(p[:, 0], p[:, 1]),
                  facets=EDGES, facet="line3", meshio="triangle6", reverse=(0, 2, 1, 5, 4, 3),
                  lumping=False, rate=3.0,
                  split=("q9", ((0, 1, 2, 4, 5, 8), (0, 2, 3, 8, 6, 7))),   # a q9 square cut 0–2
                  monomials=MONOMIALS, xdmf="Triangle_6", stencil=11.5,
                  distortion=1 / (12 * math.pi), overshoot=0.081)
