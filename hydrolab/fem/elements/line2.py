"""line2: the linear two-node line element on ξ ∈ [−1, 1] (local order: left, right)."""
from . import generated_line as g
from .element import Element

#: reference node coordinates, in local order (the sympy derivation reads them from here)
NODES = ((-1.0,), (1.0,))

ELEMENT = Element(name="line2", dim=1, order=1, reference="line", nodes=NODES,
                  shape=lambda p: g.line2_shape(p[:, 0]),
                  dshape=lambda p: g.line2_dshape(p[:, 0])[..., None],
                  facets=((0,), (1,)), facet="point", meshio="line", reverse=(1, 0),
                  lumping=True, rate=2.0, xdmf="Polyline", stencil=3)
