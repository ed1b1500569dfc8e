"""t3: the linear triangle on ξ, η ≥ 0, ξ + η ≤ 1."""
import math

from . import generated_plane as g
from .element import Element

#: reference node coordinates, in local order (the sympy derivation reads them from here)
NODES = ((0.0, 0.0), (1.0, 0.0), (0.0, 1.0))
#: local nodes of each edge (end, end), counter-clockwise
EDGES = ((0, 1), (1, 2), (2, 0))

#: the polynomial space: exponents (i, j) of ξ^i η^j
MONOMIALS = ((0, 0), (1, 0), (0, 1))

ELEMENT = Element(name="t3", dim=2, order=1, reference="triangle", nodes=NODES,
                  shape=lambda p: g.t3_shape(p[:, 0], p[:, 1]),
                  dshape=lambda p: g.t3_dshape(p[:, 0], p[:, 1]),
                  facets=EDGES, facet="line2", meshio="triangle", reverse=(0, 2, 1),
                  lumping=True, rate=2.0,
                  split=("q4", ((0, 1, 2), (0, 2, 3))),        # a q4 square cut along 0–2
                  monomials=MONOMIALS, xdmf="Triangle", stencil=7,
                  distortion=1 / (4 * math.pi), overshoot=0.05)
