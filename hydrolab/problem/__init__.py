"""The problem: conditions and time functions, the Problem of any dimension, its assembled
system and its well-posedness."""
from .builders import layer
from .conditions import (Dirichlet, DirichletDofs, Flux, Membrane, Pressure, RigidPlate,
                         Traction, drained, flux, plate, rollers, traction)
from .initial import Boxes, Projected, project
from .problem import Problem
from .system import CAPACITIES, System, assemble_system
from .timefunctions import (Field, Piecewise, TimeFunction, constant, ramp, staircase, step,
                            table)

__all__ = ["Boxes", "CAPACITIES", "Dirichlet", "DirichletDofs", "Field", "Flux", "Membrane", "Piecewise",
           "Pressure", "Problem", "Projected", "RigidPlate", "System", "TimeFunction", "Traction", "assemble_system",
           "constant", "drained", "flux", "layer", "plate", "project", "ramp", "rollers", "staircase", "step",
           "table", "traction"]
