"""hydrolab: chemo-mechanical coupling of hydrogels (Yang, Liu & Meng), derived, solved, verified.

``import hydrolab as hl`` gives what a run needs: a material, a mesh, a problem with its
conditions and time functions, the integrators and the outputs, e.g. Mandel's problem::

    problem = hl.Problem(hl.rectangle(1e-3, 0.25e-3, 16, 2),  # Q4 cells (the default)
                         rollers=("left", "bottom"), drained="right",
                         plates={"top": hl.step(-10.0)})
    for t, state in hl.integrate(problem, t_end=5540.0, n_steps=60, first_step=1.0,
                                 scheme="bdf2"):
        state.plate                                            # the plate's settlement (m)
"""
from . import allocator
allocator.keep_freed_memory()        # glibc keeps a set-up's freed arrays (hydrolab.allocator)

from .model import CONVENTIONS, Material
from .mesh import line, quarter_disc, rectangle
from .problem import (Dirichlet, Field, Flux, Membrane, Piecewise, Pressure, Problem,
                      Traction, constant, drained, flux, plate, ramp, rollers, staircase, step,
                      table, traction)
from .solve import State, geometric_times, integrate, integrate_adaptive
from . import post

__all__ = ["CONVENTIONS", "Dirichlet", "Field", "Flux", "Material", "Membrane", "Piecewise",
           "Pressure", "Problem", "State", "Traction", "constant", "drained", "flux",
           "geometric_times", "integrate", "integrate_adaptive", "line", "plate", "post",
           "quarter_disc", "ramp", "rectangle", "rollers", "staircase", "step", "table",
           "traction"]
__version__ = "0.1.0"
