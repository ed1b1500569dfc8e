"""Input and output: scenes (TOML), running them, results files (npz, XDMF), atomic writes."""
from .atomic import write_atomic
from .results import Result, write_npz, write_xdmf
from .run import run
from .scene import Scene

__all__ = ["Result", "Scene", "run", "write_atomic", "write_npz", "write_xdmf"]
