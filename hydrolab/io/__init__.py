"""Input and output: scenes (TOML), running them, results files (npz, XDMF + HDF5) published
as one unit, atomic writes, memory estimates."""
from .atomic import write_atomic
from .outputs import ResultsLock, check_output_dir, publish
from .results import Result, write_npz, write_results, write_xdmf
from .runner import run
from .scene import Scene

__all__ = ["Result", "ResultsLock", "Scene", "check_output_dir", "publish", "run",
           "write_atomic", "write_npz", "write_results", "write_xdmf"]
