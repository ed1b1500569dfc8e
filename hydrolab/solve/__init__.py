"""Solving: sparse factorizations of the step matrix, solves with prescribed values, time
schemes (one class each) and the integrators built on them."""
from .adaptive import integrate_adaptive
from .bounds import MonotonicityWarning
from .grids import geometric_times, time_grid
from .integrate import State, check_finite, initial_state, integrate
from .newton import Newton, NewtonError
from .stepping import SCHEMES, make_scheme

__all__ = ["MonotonicityWarning", "Newton", "NewtonError", "SCHEMES", "State", "check_finite",
           "geometric_times", "initial_state", "time_grid",
           "integrate", "integrate_adaptive", "make_scheme"]
