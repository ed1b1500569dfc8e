"""The one exception type for input a user can fix.

:class:`InputError` is raised wherever hydrolab refuses a value before any work (a parameter
out of its range, a key missing from a scene, two conditions that contradict each other); its
message names the parameter, its value and what is allowed.  It subclasses :class:`ValueError`,
so ``except ValueError`` in a user's code still catches it, but the command line and a sweep
catch *this* type only: a ``ValueError`` raised inside NumPy or SciPy by a bug (a shape that
does not broadcast) is a bug, shown with its traceback, not reported as bad input.
"""
from __future__ import annotations


class InputError(ValueError):
    """A refused input: the message names the parameter, its value and the allowed range."""


__all__ = ["InputError"]
