"""Where features meet: the axes a user combines (read from the code's registries), the
pairs the code refuses, all-pairs coverage, and a judge that runs one configuration and
checks it against its exact stationary state or an independent recomputation.  See
``COMBINATIONS.md`` for the table and ``tests/test_pairs.py`` for the run."""
from .axes import AXES, LOADS, OUTPUTS, REFUSALS, all_pairs, refusals_of
from .cover import cover, refused
from .driver import Outcome, judge

__all__ = ["AXES", "LOADS", "OUTPUTS", "Outcome", "REFUSALS", "all_pairs", "cover", "judge",
           "refusals_of", "refused"]
