"""q9: the biquadratic Lagrange quadrilateral on [−1, 1]² (corners, edge midpoints, centre:
gmsh's and VTK's order)."""
import math

from . import generated_plane as g
from .element import Element

#: reference node coordinates, in local order (the sympy derivation reads them from here)
NODES = ((-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0),
         (0.0, -1.0), (1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, 0.0))
#: local nodes of each edge (end, end, middle), counter-clockwise
EDGES = ((0, 1, 4), (1, 2, 5), (2, 3, 6), (3, 0, 7))

#: the polynomial space: exponents (i, j) of ξ^i η^j
MONOMIALS = tuple((i, j) for j in range(3) for i in range(3))

ELEMENT = Element(name="q9", dim=2, order=2, reference="quad", nodes=NODES,
                  shape=lambda p: g.q9_shape(p[:, 0], p[:, 1]),
                  dshape=lambda p: g.q9_dshape(p[:, 0], p[:, 1]),
                  facets=EDGES, facet="line3", meshio="quad9",
                  reverse=(0, 3, 2, 1, 7, 6, 5, 4, 8), lumping=True, rate=3.0,
                  monomials=MONOMIALS, xdmf="Quadrilateral_9", stencil=16,
                  distortion=1 / (10 * math.pi), overshoot=0.08)
