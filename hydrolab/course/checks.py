"""The checks of an exercise's test cell, each part scored on its own.

nbgrader scores a test cell 0 when it raises or writes to stderr, else by the number its last
expression shows (partial credit), else with full marks.  A test cell of the course makes a
:class:`Checks`, runs each part inside ``with checks.part("what is checked", points):`` and ends
with ``checks.score()``: a part that fails (an assertion, or an error of the answer's own
code) loses its points and says what was checked and why it failed, on stdout; a warning
raised inside a part is recorded, not printed (a warning is not a wrong answer); the cell
itself never raises, so one wrong part does not cost the others.

>>> checks = Checks("0.0")
>>> with checks.part("two and two", 1.0):
...     assert 2 + 2 == 4
>>> with checks.part("the sign", 1.0):
...     assert -1 > 0, "a negative number is not positive"
>>> checks.score()
Exercise 0.0: 1 of 2 points
  passed  two and two (1 point)
  failed  the sign (1 point): a negative number is not positive
1.0
"""
from __future__ import annotations

import numbers
import warnings
from contextlib import contextmanager
from dataclasses import dataclass, field


@dataclass
class Part:
    """One scored check: what it checks, its points, whether it passed, why not."""

    what: str
    points: float
    passed: bool
    why: str = ""


@dataclass
class Checks:
    """The parts of one exercise's checks (``exercise``: its number, for the summary)."""

    exercise: str
    parts: list = field(default_factory=list)
    warnings: list = field(default_factory=list)

    @contextmanager
    def part(self, what: str, points: float):
        """Run the block as one part worth ``points``: an AssertionError (its message kept)
        or any other error of the answer fails it; warnings are recorded in
        :attr:`warnings`."""
        with warnings.catch_warnings(record=True) as seen:
            warnings.simplefilter("always")
            try:
                yield
            except AssertionError as e:
                self.parts.append(Part(what, points, False, str(e) or "the check does not hold"))
            except Exception as e:                  # the answer's own error: this part fails
                self.parts.append(Part(what, points, False, f"{type(e).__name__}: {e}"))
            else:
                self.parts.append(Part(what, points, True))
        self.warnings += [str(w.message) for w in seen]

    def score(self) -> float:
        """Print each part's result and return the points earned (nbgrader's partial credit)."""
        earned = sum(p.points for p in self.parts if p.passed)
        total = sum(p.points for p in self.parts)
        print(f"Exercise {self.exercise}: {earned:g} of {total:g} points")
        for p in self.parts:
            unit = "point" if p.points == 1 else "points"
            print(f"  {'passed' if p.passed else 'failed'}  {p.what} ({p.points:g} {unit})"
                  + ("" if p.passed else f": {p.why}"))
        return float(earned)


def at(expression, value: float) -> float:
    """The number an answer's expression takes at ``value``: a plain number as it is, a sympy
    expression with its one free symbol set to ``value``, whatever that symbol's name and
    assumptions (an answer may build its own ``Symbol("omega")``).

    >>> import sympy as sp
    >>> at(sp.Symbol("w") ** 2 + 1, 2.0), at(sp.Symbol("omega", positive=True) / 2, 3.0), at(0.5, 9.0)
    (5.0, 1.5, 0.5)
    """
    if isinstance(expression, numbers.Number):
        return float(expression)
    free = sorted(getattr(expression, "free_symbols", ()), key=str)
    if len(free) > 1:
        raise AssertionError(f"{expression} has the symbols {free}: allowed one")
    return float(expression.subs(free[0], value) if free else expression)
