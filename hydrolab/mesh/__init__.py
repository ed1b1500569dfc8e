"""Meshes: the Mesh record, line, rectangle and quarter-disc generators, named sets, moved
and distorted meshes, nodes by position, meshio input."""
from .line import line
from .checks import check_cells
from .mesh import Mesh
from .meshio_io import from_meshio
from .rectangle import SIDES, compact, graded_coordinates, rectangle
from .sets import with_facet_set, with_node_set, with_region
from .transform import DISTORTION_LIMITS, distorted, moved, nearest_node, nodes_at
from .quarter_disc import QUARTER_DISC_SIDES, concentric_map, quarter_disc

__all__ = ["DISTORTION_LIMITS", "Mesh", "QUARTER_DISC_SIDES", "SIDES", "check_cells",
           "compact", "concentric_map", "distorted", "from_meshio", "graded_coordinates", "line", "moved",
           "nearest_node", "nodes_at", "quarter_disc", "rectangle", "with_facet_set",
           "with_node_set", "with_region"]
