"""One configuration of the axes as a problem and a run: a bar (1D, x in [0, L]) or a
square (2D, [0, A] × [0, A]; x is the radius r on a body of revolution) on rollers
(u = 0 at x = 0 in 1D; u_x = 0 on the left, the axis, and u_y = 0 on the bottom in 2D),
loaded on its far side (right in 1D, top in 2D) by one load of the ``load`` axis whose time
history is of the ``time`` axis and which is constant from :data:`T_LOAD` on.

* ``c``: the concentration c_b there, nothing mechanical; ``u``: a displacement δ of that
  side, drained there (c = 0); ``traction``, ``pressure``, ``plate`` (a rigid plate carrying
  a force): a total stress S on it, drained; ``flux``: an outward ion flux q there, the body
  otherwise closed (no stationary state: its content falls at the rate q × area);
  ``membrane``: a skin of Biot number 10 to a bath at c_b, the body otherwise closed (its
  stationary state is the concentration load's: c = c_b everywhere).

The ``initial`` axis: "drained" starts at c = 0 with u in equilibrium; "undrained" places
c = :data:`INITIAL_C` in the undeformed body, which takes its undrained equilibrium at t0.

At :data:`T_END`, thirty diffusion times, every other load has reached a stationary state
that is uniform (exact for every element): see :mod:`hydrolab.verify.pairs.exact`.
"""
from __future__ import annotations

import numpy as np

from ...fem.elements import get
from ...mesh import line, rectangle
from ...model import Material
from ...problem import (Dirichlet, Field, Flux, Membrane, Pressure, Problem, RigidPlate,
                        Traction)
from ...problem import timefunctions as tf

MATERIAL = Material()                    # Table 1, the swelling convention
A = 1e-3                                 # m: the bar's length, the square's side
TAU = A**2 / MATERIAL.D                  # s: a diffusion time
T_LOAD, T_END, N_STEPS = 2 * TAU, 30 * TAU, 300
#: the loads' final values (SI): c_b (mol/m³), δ (m), S (Pa, tension > 0), q (mol/(m² s))
#: (the flux takes 0.2 mol/m³ out of the bar by T_END, far from c0 + c < 0)
FINAL = {"c": 10.0, "u": 1e-6, "traction": 1e4, "pressure": 1e4, "plate": 1e4, "flux": 1e-9,
         "membrane": 10.0}
#: the initial c (mol/m³) of the undrained start (the ions placed in the undeformed body; the
#: drained start begins at c = 0): the stationary end does not depend on it (every load but
#: the flux drains or bathes the body, and the flux's check is a rate)
INITIAL_C = 5.0
#: the membrane's permeance (m/s): Biot number h A / D = 10 (its slowest mode, β₁ = 1.43,
#: decays like e^(−0.62 t/τ): below 1e-7 of the load by T_END)
H_MEMBRANE = 10.0 * MATERIAL.D / A
#: steps of the printed Eq. (38), which blows up: enough to see it, before it overflows
PRINTED_STEPS = 40


def area(geometry: str) -> float:
    """The loaded side's area: 1 (per m² of a 1D bar), A (m per unit thickness), π A² (m²,
    the top of a body of revolution)."""
    return {"1d": 1.0, "strain": A, "stress": A, "axisymmetric": np.pi * A**2}[geometry]


def history(kind: str, value: float):
    """A load of final ``value`` with a time history of ``kind``, constant from T_LOAD on."""
    if kind == "constant":
        return tf.constant(value)
    if kind == "ramp":
        return tf.ramp(value, duration=T_LOAD)
    if kind == "step":
        return tf.step(value, start=T_LOAD / 2)
    if kind == "staircase":
        return tf.staircase(value / 2, interval=T_LOAD / 2, count=2)
    if kind == "table":
        return tf.table([0.0, T_LOAD / 2, T_LOAD], [0.0, value / 3, value])
    return Field(lambda p, t: np.full(len(p), value * min(t / T_LOAD, 1.0)))


def mesh_of(config: dict):
    """The mesh: 3 line cells in 1D, a 2 × 2 grid (of squares or their halves) in 2D."""
    el = config["element"]
    if config["geometry"] == "1d":
        return line(A, 3, max(get(el).order, 1) if get(el).dim == 1 else 1)
    return rectangle(A, A, 2, 2, el)


def problem_of(config: dict) -> Problem:
    """The :class:`Problem` of a configuration (refusals raise here, before any work)."""
    one = config["geometry"] == "1d"
    far, normal = ("right", "u") if one else ("top", "uy")
    load = config["load"]
    undrained = config.get("initial", "drained") == "undrained"
    scale = area(config["geometry"]) if load == "plate" else 1.0       # a force: S × area
    value = history(config["time"], FINAL[load] * scale)
    rollers = (Dirichlet("u", "left", 0.0),) if one else (
        Dirichlet("ux", "left", 0.0), Dirichlet("uy", "bottom", 0.0))
    drained = () if load in ("c", "flux", "membrane") else (Dirichlet("c", far, 0.0),)
    extra = {"c": lambda: {"dirichlet": (Dirichlet("c", far, value),)},
             "u": lambda: {"dirichlet": (Dirichlet(normal, far, value),)},
             "traction": lambda: {"tractions": (Traction(far, value if one else (0.0, value)),)},
             "pressure": lambda: {"pressures": (Pressure(far, value),)},
             "plate": lambda: {"plates": (RigidPlate(far, normal, value),)},
             "flux": lambda: {"fluxes": (Flux(far, value),)},
             "membrane": lambda: {"membranes": (Membrane(far, H_MEMBRANE, value),)}}[load]()
    dirichlet = rollers + drained + extra.pop("dirichlet", ())
    return Problem(mesh_of(config), get(config["element"]), MATERIAL, dirichlet=dirichlet,
                   plane=None if one else config["geometry"], model=config["model"],
                   initial_c=INITIAL_C if undrained else 0.0,
                   initial_equilibrium="undrained" if undrained else "drained", **extra)


#: the schemes whose stiff modes decay by a factor near −1 a step (θ = 1/2 on c's rows):
#: N_STEPS steps; the others (r → 0 or −1/3 for stiff modes) take N_STEPS / 4
UNDAMPED = ("crank-nicolson", "startup", "paper-corrected")


def steps(scheme: str = "") -> int:
    """The number of fixed steps of the scheme's run."""
    if scheme == "paper-printed":
        return PRINTED_STEPS
    return N_STEPS if scheme in UNDAMPED else N_STEPS // 4


def times(scheme: str = "") -> np.ndarray:
    """The fixed-step grid (s): uniform, N_STEPS steps of a tenth of a diffusion time for the
    schemes that barely damp stiff modes (|r| = 0.93 on the stiffest of these meshes: 1e-12
    after 400 steps), a quarter as many for the others; the first PRINTED_STEPS steps of a
    tenth for the printed Eq. (38)."""
    return np.linspace(0.0, t_end(scheme), steps(scheme) + 1)


def t_end(scheme: str = "") -> float:
    """The run's end (s): T_END, or the end of the printed scheme's PRINTED_STEPS steps (of
    the same length)."""
    return TAU / 10 * PRINTED_STEPS if scheme == "paper-printed" else T_END


def run(config: dict) -> tuple[Problem, list]:
    """The problem and its states [(t, State), ...] under the configuration's scheme,
    capacity, load start and solver."""
    from ...solve import integrate, integrate_adaptive
    p = problem_of(config)
    common = {"capacity": config["capacity"], "solver": config["solver"]}
    if config["scheme"] == "adaptive":
        changes = (T_LOAD / 2, T_LOAD)
        states = list(integrate_adaptive(p, T_END, tol=1e-5, outputs=changes,
                                         jump=config["start"], **common))
    else:
        scheme, extra = config["scheme"], {}
        if scheme == "startup":
            scheme, extra = "crank-nicolson", {"startup": 2}
        elif scheme == "theta":
            extra = {"theta": 0.75}
        states = list(integrate(p, times(scheme), scheme, jump=config["start"], **common, **extra))
    return p, states


__all__ = ["A", "FINAL", "PRINTED_STEPS", "UNDAMPED", "area", "steps", "t_end", "MATERIAL", "N_STEPS", "TAU", "T_END", "T_LOAD", "history",
           "problem_of", "run", "times"]
