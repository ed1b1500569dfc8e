"""Meshes: the Mesh record, line and rectangle generators, named sets, meshio input."""
from .line import line
from .checks import check_cells
from .mesh import Mesh
from .meshio_io import from_meshio
from .rectangle import SIDES, graded_coordinates, rectangle
from .sets import with_facet_set, with_node_set, with_region

__all__ = ["Mesh", "SIDES", "check_cells", "from_meshio", "graded_coordinates", "line", "rectangle",
           "with_facet_set", "with_node_set", "with_region"]
