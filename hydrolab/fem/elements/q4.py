"""q4: the bilinear quadrilateral on [−1, 1]² (corners counter-clockwise from (−1, −1))."""
import math

from . import generated_plane as g
from .element import Element

#: reference node coordinates, in local order (the sympy derivation reads them from here)
NODES = ((-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0))
#: local nodes of each edge (end, end), counter-clockwise
EDGES = ((0, 1), (1, 2), (2, 3), (3, 0))

#: the polynomial space: exponents (i, j) of ξ^i η^j
MONOMIALS = ((0, 0), (1, 0), (0, 1), (1, 1))

ELEMENT = Element(name="q4", dim=2, order=1, reference="quad", nodes=NODES,
                  shape=lambda p: g.q4_shape(p[:, 0], p[:, 1]),
                  dshape=lambda p: g.q4_dshape(p[:, 0], p[:, 1]),
                  facets=EDGES, facet="line2", meshio="quad", reverse=(0, 3, 2, 1),
                  lumping=True, rate=2.0,
                  monomials=MONOMIALS, xdmf="Quadrilateral", stencil=9,
                  distortion=1 / (4 * math.pi), overshoot=0.042)
