"""Where features meet: every pair of values of two axes verified or refused.

All-pairs coverage (``hydrolab.verify.pairs.cover``) gives the configurations; each accepted
one is run and held to its exact stationary state or an independent recomputation, each
refused one must be refused before any work with a message naming both parts.  The table in
the reference page ``docs/combinations.md`` and ``COMBINATIONS.md`` is what the axes generate: a new axis value without its
row fails here."""
import dataclasses
import re
from pathlib import Path

import numpy as np
import pytest

import pages

from hydrolab import post
from hydrolab.errors import InputError
from hydrolab.problem import conditions
from hydrolab.verify.pairs import AXES, all_pairs, cover, judge, refused
from hydrolab.verify.pairs import axes as axes_module
from hydrolab.verify.pairs import table

pytestmark = pytest.mark.xdist_group("test_pairs")   # one worker: the time test sees all runs

ROOT = Path(__file__).resolve().parent.parent
ACCEPTED, REFUSED = cover()
SECONDS = {}


def sweep_point(tables: dict, source: str, output: str) -> dict:
    """The configuration run as a sweep runs a point: its [[output]] tables read by the
    sweep file's reader, the scene's tables by the task (what a worker runs)."""
    pytest.importorskip("distributed", reason="pip install 'hydrolab[sweep]'")
    from hydrolab.sweep import spec, task
    if output != "probes":
        spec.output_of({"kind": output, "probe": "p0"}, f"{source}: output[0]")
    outputs = tuple(spec.output_of({"kind": "history", "probe": f"p{k}", "field": f},
                                   f"{source}: output") for k in range(2) for f in ("c", "u"))
    result = task.run_point(tables, source, (), outputs)
    if result["status"] != "ok":
        raise InputError(result["message"])              # a refused point is recorded so
    return {f"p{k}_{f}": result["values"][f"history_p{k}_{f}"] for k in range(2) for f in ("c", "u")}


def _id(config: dict) -> str:
    return "-".join(str(v) for v in config.values())


@pytest.mark.parametrize("config", ACCEPTED, ids=_id)
def test_an_accepted_combination_is_verified(config):
    outcome = judge(config, sweep_point)
    SECONDS[_id(config)] = outcome.seconds
    assert outcome.status == "verified"


@pytest.mark.parametrize("config", REFUSED, ids=_id)
def test_a_refused_combination_is_refused_naming_both_parts(config):
    outcome = judge(config, sweep_point)
    SECONDS[_id(config)] = outcome.seconds
    assert outcome.status == "refused"


def test_the_cover_holds_every_pair_once_at_least():
    seen_ok = {p for c in ACCEPTED for p in _pairs(c)}
    refused_pairs = {p for p in all_pairs() if refused(p)}
    assert seen_ok == set(all_pairs()) - refused_pairs           # accepted: every one run
    assert all(any(set(_pairs(c)) >= {p} for c in REFUSED) for p in refused_pairs)
    assert not any(refused(p) for c in ACCEPTED for p in _pairs(c))


def _pairs(config):
    names = list(AXES)
    return [(a, config[a], b, config[b]) for i, a in enumerate(names) for b in names[i + 1:]]


def test_the_loads_are_the_condition_classes_and_the_outputs_the_public_functions():
    classes = {n for n, v in vars(conditions).items() if dataclasses.is_dataclass(v) and
               isinstance(v, type) and v.__module__ == conditions.__name__}
    load_classes = {"c": "Dirichlet", "u": "Dirichlet", "traction": "Traction", "pressure": "Pressure",
                    "membrane": "Membrane",
                    "plate": "RigidPlate", "flux": "Flux"}
    assert set(load_classes) == set(axes_module.LOADS)
    assert classes == set(load_classes.values())
    not_outputs = {"fit_rate", "l2_error", "l2_norm", "locate"}     # errors and a point search
    named = {f.split(".")[-1] for f in axes_module.OUTPUT_FUNCTIONS.values()}
    assert set(post.__all__) - not_outputs <= named


def test_the_table_on_the_combinations_page_and_the_full_page_are_what_the_axes_generate():
    readme = pages.text("combinations")
    quoted = float(re.search(r"about (\d+) s of one core", readme).group(1))
    assert table.page_block(readme) == table.summary(quoted)
    assert (ROOT / "COMBINATIONS.md").read_text() == table.page()


def test_a_new_axis_value_without_its_row_fails(monkeypatch):
    """A scheme added to the registry changes the generated table (the table test fails until
    it is written) and, until the scenario knows it, its configurations fail the judge."""
    monkeypatch.setitem(AXES, "scheme", AXES["scheme"] + ("new-scheme",))
    readme = pages.text("combinations")
    quoted = float(re.search(r"about (\d+) s of one core", readme).group(1))
    assert table.page_block(readme) != table.summary(quoted)
    config = dict(ACCEPTED[0], scheme="new-scheme", sweep="none")
    with pytest.raises(AssertionError, match="refused, though no refusal applies"):
        judge(config)


def test_the_quoted_time_is_the_measured_one():
    """Run last in the module (pytest keeps the file's order on a worker): the combinations
    page's figure for all the configurations' runs, within a factor 3 of what they took here."""
    if len(SECONDS) < len(ACCEPTED) + len(REFUSED):
        pytest.skip("the configurations ran on other workers or were deselected")
    readme = pages.text("combinations")
    quoted = float(re.search(r"about (\d+) s of one core", readme).group(1))
    total = sum(SECONDS.values())
    print(f"{len(SECONDS)} configurations in {total:.1f} s (quoted: about {quoted:.0f} s)")
    assert quoted / 3 <= total <= 3 * quoted


def test_the_divergence_judge_tells_a_blow_up_from_a_settling_run():
    """The printed Eq. (38) is judged by its divergence: a slow exponential growth, plain or
    alternating in sign, counts; a run settling to its state (monotone or oscillating) does
    not."""
    from types import SimpleNamespace
    from hydrolab.verify.pairs.checks import divergence_error
    states = lambda peaks: [(0.0, SimpleNamespace(c=np.array([p]))) for p in peaks]
    k = np.arange(40)
    assert divergence_error(states(1.0165 ** k)) == 0.0                      # 1.7 % a step
    assert divergence_error(states(1.05 ** k * (1 + 0.5 * (-1) ** k))) == 0.0  # alternating
    assert divergence_error(states(1 - np.exp(-k / 5))) == np.inf             # settling
    assert divergence_error(states(1 + 0.9 ** k * (-1) ** k)) == np.inf      # damped swing
