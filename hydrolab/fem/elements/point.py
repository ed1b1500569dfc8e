"""The point: the facet of a 1D cell (the boundary of a line is its end nodes)."""
import numpy as np

from .element import Element

ELEMENT = Element(name="point", dim=0, order=0, reference="point", nodes=((),),
                  shape=lambda p: np.ones((np.shape(p)[0], 1)),
                  dshape=lambda p: np.zeros((np.shape(p)[0], 1, 0)), meshio="vertex",
                  rate=0.0)
