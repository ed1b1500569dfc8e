"""line3: the quadratic three-node line element on ξ ∈ [−1, 1] (local order: left, right,
middle; meshio's and gmsh's "line3")."""
from . import generated_line as g
from .element import Element

#: reference node coordinates, in local order (the sympy derivation reads them from here)
NODES = ((-1.0,), (1.0,), (0.0,))

ELEMENT = Element(name="line3", dim=1, order=2, reference="line", nodes=NODES,
                  shape=lambda p: g.line3_shape(p[:, 0]),
                  dshape=lambda p: g.line3_dshape(p[:, 0])[..., None],
                  facets=((0,), (1,)), facet="point", meshio="line3", reverse=(1, 0, 2),
                  lumping=True, rate=3.0, xdmf="Edge_3", stencil=4,
                  overshoot=0.030)
