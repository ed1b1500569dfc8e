"""q8: the serendipity quadrilateral on [−1, 1]² (corners, then edge midpoints: gmsh's and
VTK's order), the quadratic element without the centre node of q9.

Its space is the eight monomials of q9 without ξ²η² (Zienkiewicz & Taylor, *The Finite
Element Method*, vol. 1, §8.7); its shape functions follow from that space and the nodes
(``hydrolab/derive/plane.py``).  Lumping is not admissible: the row sums of its mass matrix
are negative at the corners (−1/12 of the cell's area each, +1/3 at the midpoints).  On
affine cells (a rectangle's mesh) it is third order in L2 like q9; on curved or strongly
distorted cells serendipity elements lose that (they do not contain every quadratic of x, y).
"""
import math

from . import generated_plane as g
from .element import Element

#: reference node coordinates, in local order (the sympy derivation reads them from here)
NODES = ((-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0),
         (0.0, -1.0), (1.0, 0.0), (0.0, 1.0), (-1.0, 0.0))
#: local nodes of each edge (end, end, middle), counter-clockwise
EDGES = ((0, 1, 4), (1, 2, 5), (2, 3, 6), (3, 0, 7))

#: the polynomial space: exponents (i, j) of ξ^i η^j (q9's without ξ²η²)
MONOMIALS = ((0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2), (2, 1), (1, 2))

ELEMENT = Element(name="q8", dim=2, order=2, reference="quad", nodes=NODES,
                  shape=lambda p: g.q8_shape(p[:, 0], p[:, 1]),
                  dshape=lambda p: g.q8_dshape(p[:, 0], p[:, 1]),
                  facets=EDGES, facet="line3", meshio="quad8",
                  reverse=(0, 3, 2, 1, 7, 6, 5, 4), lumping=False, rate=3.0,
                  split=("q9", ((0, 1, 2, 3, 4, 5, 6, 7),)),   # a q9 square without its centre
                  monomials=MONOMIALS, xdmf="Quadrilateral_8", stencil=47 / 3,
                  distortion=1 / (10 * math.pi),   # c = 5, as q9 (an LP over nodal values
                                                   # with |∂f| <= 1 bounds both by 4)
                  overshoot=0.054)
