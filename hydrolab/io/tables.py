"""Validated reads from the tables of a scene file: each names the key and its allowed range
when a value is out of it (the rules of a scene, kept out of :mod:`hydrolab.io.scene`)."""
from __future__ import annotations

import math
from ..errors import InputError

NUM = (int, float)


def fail(where: str, message: str):
    raise InputError(f"{where}: {message}")


def check_keys(table: dict, where: str, required: set, optional: set) -> None:
    if not isinstance(table, dict):
        fail(where, f"expected a table, got {type(table).__name__}")
    unknown = set(table) - required - optional
    if unknown:
        fail(where, f"unknown key(s) {sorted(unknown)}; allowed {sorted(required | optional)}")
    missing = required - set(table)
    if missing:
        fail(where, f"missing key(s) {sorted(missing)}")


def number(table, key, where, low=-math.inf, high=math.inf, strict_low=False, default=None):
    v = table.get(key, default)
    ok = isinstance(v, NUM) and not isinstance(v, bool) and math.isfinite(v)
    ok = ok and (v > low if strict_low else v >= low) and v <= high
    if not ok:
        lo = ">" if strict_low else ">="
        bounds = (f" {lo} {low}" if low > -math.inf else "") + (f" and <= {high}" if high < math.inf else "")
        fail(f"{where}.{key}", f"{v!r} is out of range: allowed a finite number{bounds}")
    return float(v)


def integer(table, key, where, low=1, default=None):
    v = table.get(key, default)
    if not (isinstance(v, int) and not isinstance(v, bool) and v >= low):
        fail(f"{where}.{key}", f"{v!r} is out of range: allowed an integer >= {low}")
    return v


def choice(table, key, where, allowed, default=None):
    v = table.get(key, default)
    if v not in allowed:
        fail(f"{where}.{key}", f"{v!r} is out of range: allowed one of {sorted(allowed)}")
    return v
