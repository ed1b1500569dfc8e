"""Time schemes, one class each behind one protocol (:mod:`.scheme`), and their names.

=================== ======================================================================
name                scheme
=================== ======================================================================
"backward-euler"    θ = 1 on the conservation rows, equilibrium at t_{n+1}
"crank-nicolson"    θ = ½ on the conservation rows, equilibrium at t_{n+1}
"theta"             any 0 ≤ θ ≤ 1 (``theta=``, default ½)
"bdf2"              variable-step BDF2, started by one backward-Euler step
"tr-bdf2"           TR-BDF2 (γ = 2 − √2): one step, two stages, L-stable, second order
"paper-printed"     Eq. (38) as printed (θ on both rows, −X, K_c = −∫∇NᵀD∇N)
"paper-corrected"   Eq. (38) with the derived signs (θ on both rows)
=================== ======================================================================
"""
from __future__ import annotations

import numbers

from .bdf2 import BDF2
from .literal import Literal38
from .operators import Operators
from .scheme import Scheme
from .startup import WithStartup
from .theta import BACKWARD_EULER, CRANK_NICOLSON, Theta
from .trbdf2 import TRBDF2
from ...errors import InputError

SCHEMES = ("backward-euler", "crank-nicolson", "theta", "bdf2", "tr-bdf2", "paper-printed",
           "paper-corrected")
DEFAULT_SCHEME = "backward-euler"   # integrate's, a scene's and the sliders' default
_FIXED = {"backward-euler": BACKWARD_EULER, "crank-nicolson": CRANK_NICOLSON, "bdf2": BDF2(),
          "tr-bdf2": TRBDF2()}


def _theta(name: str, theta, low_open: bool) -> float:
    theta = 0.5 if theta is None else theta
    ok = isinstance(theta, numbers.Real) and 0 <= theta <= 1 and (theta > 0 or not low_open)
    if not ok:
        raise InputError(f"theta = {theta!r} is out of range for scheme {name!r}: allowed "
                         + ("0 < theta <= 1" if low_open else "0 <= theta <= 1"))
    return float(theta)


def make_scheme(name: str, theta: float | None = None, startup: int = 0) -> Scheme:
    """The scheme called ``name`` (see the table above), with its θ and ``startup``
    backward-Euler steps first.  A θ that the scheme fixes otherwise is refused."""
    if name not in SCHEMES:
        raise InputError(f"scheme = {name!r} is out of range: allowed one of {SCHEMES}")
    if not (isinstance(startup, numbers.Integral) and startup >= 0):
        raise InputError(f"startup = {startup!r} is out of range: allowed an integer >= 0")
    if name in _FIXED:
        scheme = _FIXED[name]
        if theta is not None and theta != scheme.theta:
            raise InputError(f"theta = {theta!r} is out of range for scheme {name!r}: allowed "
                             f"None (the scheme's θ is {scheme.theta}); use scheme='theta'")
    elif name == "theta":
        scheme = Theta(_theta(name, theta, low_open=False))
    else:
        scheme = Literal38(_theta(name, theta, low_open=True), printed=name == "paper-printed",
                           name=name)
    return WithStartup(scheme, startup) if startup else scheme


__all__ = ["BACKWARD_EULER", "BDF2", "CRANK_NICOLSON", "DEFAULT_SCHEME", "Literal38", "Operators", "SCHEMES",
           "Scheme", "TRBDF2", "Theta", "WithStartup", "make_scheme"]
