"""The axes a user combines, read from the code's own registries, and the pairs of values the
code refuses (each refusal names both parts).

Every axis value comes from the registry that defines it (the elements, the planes, the model
ladder, the capacities, the time schemes, the time functions, the jump options, the initial
equilibria, the solvers),
so a value added there appears here, and in the combination table, without its row until it
is verified or refused.  The loads and the outputs are the condition classes of
:mod:`hydrolab.problem.conditions` and the outputs of :mod:`hydrolab.post` and
:mod:`hydrolab.io`, listed here and held to those modules by the tests.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

from ...fem.elements import ELEMENTS
from ...model.constitutive import PLANES
from ...problem.ladder import MODELS
from ...problem.problem import INITIAL_EQUILIBRIA
from ...problem.system import CAPACITIES
from ...problem.timefunctions import KINDS as TIME_KINDS
from ...solve.integrate import JUMPS
from ...solve.linsolve import KINDS as SOLVERS
from ...solve.stepping import SCHEMES

#: the start-up (two backward-Euler steps before Crank-Nicolson) and adaptive BDF2
EXTRA_SCHEMES = ("startup", "adaptive")
LOADS = ("c", "u", "traction", "pressure", "plate", "flux", "membrane")
#: each output and the public function that gives it
OUTPUT_FUNCTIONS = {"probes": "post.interpolate", "strain": "post.strain", "stress": "post.stress",
                    "flux": "post.ion_flux", "content": "post.ion_content", "energy": "post.energy",
                    "reaction": "post.reaction", "plate": "post.plates.plate_forces",
                    "npz": "io.write_npz", "xdmf": "io.write_xdmf"}
OUTPUTS = tuple(OUTPUT_FUNCTIONS)
#: what a sweep reads of a run (its [[output]] kinds are summaries of the probes)
SWEEP_OUTPUTS = ("probes",)
SWEEP_TIME = TIME_KINDS                      # a scene's time functions (no Field)

AXES: dict[str, tuple[str, ...]] = {
    "geometry": ("1d",) + tuple(PLANES),
    "element": tuple(e for e in ELEMENTS if ELEMENTS[e].dim > 0),
    "model": MODELS,
    "capacity": CAPACITIES,
    "scheme": SCHEMES + EXTRA_SCHEMES,
    "load": LOADS,
    "time": TIME_KINDS + ("field",),
    "start": JUMPS,
    "initial": INITIAL_EQUILIBRIA,
    "output": OUTPUTS,
    "solver": SOLVERS,
    "sweep": ("none", "sweep"),
}


@dataclass(frozen=True)
class Refusal:
    """Two axis values the code refuses together: ``when(a, b)`` on the two values, and the
    words (regular expressions) the message must hold, naming both parts."""

    first: str
    second: str
    when: object
    names: tuple
    why: str

    def applies(self, config: dict) -> bool:
        return self.first in config and self.second in config and \
            bool(self.when(config[self.first], config[self.second]))


def _dim(geometry: str) -> int:
    return 1 if geometry == "1d" else 2


def _in_scene(axis: str, value: str) -> bool:
    """Whether a scene file (what a sweep runs) can say ``value`` of ``axis``."""
    return {"scheme": value not in EXTRA_SCHEMES, "time": value in SWEEP_TIME,
            "output": value in SWEEP_OUTPUTS, "solver": value == "auto"}.get(axis, True)


REFUSALS = (
    Refusal("geometry", "element", lambda g, e: ELEMENTS[e].dim != _dim(g),
            (r"element", r"\b{element}\b", r"\b{dim}D\b"),
            "the element does not fit the mesh's dimension"),
    Refusal("geometry", "model", lambda g, m: g == "stress" and m == "finite-strain",
            (r"model = '{model}'", r"plane = '{geometry}'"),
            "in plane stress rung 2's thickness stretch would be a local unknown (not built)"),
    Refusal("element", "capacity", lambda e, c: c == "lumped" and not ELEMENTS[e].lumping,
            (r"capacity = 'lumped'", r"element {element}"),
            "the element's row sums vanish at its corners"),
    Refusal("model", "scheme", lambda m, s: m != "linear" and s.startswith("paper-"),
            (r"scheme = '{scheme}'", r"model = '{model}'"),
            "Newton serves the θ family and BDF2"),
    Refusal("geometry", "load", lambda g, ld: g == "1d" and ld == "pressure",
            (r"pressure", r"1D mesh"), "a pressure is a 2D load (in 1D a traction)"),
    Refusal("load", "time", lambda ld, t: ld == "plate" and t == "field",
            (r"plate force", r"Field"), "a plate's force is one number at a time"),
    Refusal("model", "output", lambda m, o: m != "linear" and o == "energy",
            (r"energy", r"model = '{model}'"), "the quadratic energy is the linear model's"),
    Refusal("solver", "scheme", lambda s, k: k.startswith("paper-") and s not in ("auto", "lu"),
            (r"solver = '{solver}'", r"scheme = '{scheme}'"),
            "the literal (38) step matrix is not symmetric"),
) + tuple(Refusal("sweep", axis, lambda s, v, axis=axis: s == "sweep" and not _in_scene(axis, v),
                  (r"sweep", r"solver" if axis == "solver" else "{" + axis + "}"),
                  f"a sweep runs scenes, and a scene cannot say this {axis}")
          for axis in ("scheme", "time", "output", "solver"))


def refusals_of(config: dict) -> list[Refusal]:
    """The refusals that apply to a (possibly partial) configuration."""
    return [r for r in REFUSALS if r.applies(config)]


def expected_words(refusal: Refusal, config: dict) -> list[str]:
    """The regular expressions the refusal's message must match for ``config``."""
    fill = dict(config, dim=_dim(config.get("geometry", "1d")))
    return [w.format(**{k: re.escape(str(v)) for k, v in fill.items()}) for w in refusal.names]


def all_pairs() -> list[tuple[str, str, str, str]]:
    """Every pair of values of two different axes: (axis, value, axis, value)."""
    names = list(AXES)
    return [(a, va, b, vb) for i, a in enumerate(names) for b in names[i + 1:]
            for va in AXES[a] for vb in AXES[b]]


__all__ = ["AXES", "LOADS", "OUTPUTS", "OUTPUT_FUNCTIONS", "REFUSALS", "Refusal", "all_pairs", "expected_words",
           "refusals_of"]
