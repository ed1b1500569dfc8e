"""All-pairs coverage: few configurations (one value per axis) in which every pair of values
of two axes appears at least once.  A pair the code refuses is covered by a configuration of
its own whose only refusal is that pair (so its message can be read for both parts); every
other pair by configurations the code accepts.  Greedy (each axis takes the value that covers
the most pairs still open, ties to the registry's first), deterministic."""
from __future__ import annotations

from .axes import AXES, all_pairs, refusals_of


def _pairs_of(config: dict) -> set:
    names = [a for a in AXES if a in config]
    return {(a, config[a], b, config[b]) for i, a in enumerate(names) for b in names[i + 1:]}


def refused(pair) -> bool:
    """Whether the code refuses the pair: a refusal names it, or every configuration holding
    it meets one (finite strain, 1D only, with a 2D element: the dimension refuses)."""
    a, va, b, vb = pair
    if refusals_of({a: va, b: vb}):
        return True
    try:
        _fill({a: va, b: vb}, set(), 0)
    except LookupError:
        return True
    return False


def _fill(config: dict, open_pairs: set, allowed_refusals: int) -> dict:
    for axis, values in AXES.items():
        if axis in config:
            continue
        best, best_gain = None, -1
        for v in values:
            trial = dict(config, **{axis: v})
            if len(refusals_of(trial)) > allowed_refusals:
                continue
            gain = len(_pairs_of(trial) & open_pairs)
            if gain > best_gain:
                best, best_gain = v, gain
        if best is None:
            raise LookupError(f"no value of {axis} fits {config}")
        config[axis] = best
    return config


def cover() -> tuple[list[dict], list[dict]]:
    """(accepted, refused): configurations covering every accepted pair, and one per refused
    pair."""
    pairs = all_pairs()
    open_pairs = {p for p in pairs if not refused(p)}
    accepted = []
    while open_pairs:
        a, va, b, vb = min(open_pairs, key=pairs.index)
        config = _fill({a: va, b: vb}, open_pairs, 0)
        accepted.append({k: config[k] for k in AXES})
        open_pairs -= _pairs_of(config)
    refusals = []
    for a, va, b, vb in (p for p in pairs if refused(p)):
        own = max(1, len(refusals_of({a: va, b: vb})))
        config = _fill({a: va, b: vb}, set(), own)
        config = {k: config[k] for k in AXES}
        if config not in refusals:                # two refused pairs may fill alike
            refusals.append(config)
    return accepted, refusals


__all__ = ["cover", "refused"]
