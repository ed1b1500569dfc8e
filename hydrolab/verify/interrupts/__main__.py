"""``python -m hydrolab.verify.interrupts [TRIALS] [PHASE ...]``: the counts per phase."""
import sys

from .cases import CASES
from .harness import format_table, measure

if __name__ == "__main__":
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 20
    names = sys.argv[2:] or list(CASES)
    print(format_table(measure(names, n), n))
