"""The pre-flight time estimate (hydrolab.io.workload) against the measured time of a run,
for shipped scenes and variants spanning 1D and 2D, linear and Newton, few and many steps.

Prints measured / estimated per scene: the constants are fitted to these, so the ratios show
how far the fit is from each (the estimate is an order of magnitude, a refusal's basis; the
the scenes page states the limit, not these numbers).  ``python benchmarks/work_estimate.py``.
"""
import copy
import time

from hydrolab.course.examples import SCENES
from hydrolab.io import Scene, run, workload
import tomllib


def variant(name, **time_changes):
    with open(SCENES / f"{name}.toml", "rb") as f:
        data = tomllib.load(f)
    data = copy.deepcopy(data)
    model = time_changes.pop("model", None)
    if model:
        data["model"] = model
    for key in ("nx", "ny"):
        if key in time_changes:
            data["geometry"][key] = time_changes.pop(key)
    data["time"].update(time_changes)
    return data


CASES = {
    "example2_reduced_1d, 4000 steps": variant("example2_reduced_1d", n_steps=4000),
    "example2_reduced_1d finite strain, 400 steps": variant("example2_reduced_1d", n_steps=400,
                                                            model="finite-strain"),
    "example3_traction": variant("example3_traction"),
    "example3_traction, 400 steps": variant("example3_traction", n_steps=400),
    "gallery_mandel": variant("gallery_mandel"),
    "gallery_cryer": variant("gallery_cryer"),
    "example4_symmetric_load": variant("example4_symmetric_load"),
    "example3_traction on 264 × 48 cells": variant("example3_traction", nx=264, ny=48),
}


def main():
    print(f"PER_STEP = {workload.PER_STEP:g} s, PER_UNKNOWN_STEP = {workload.PER_UNKNOWN_STEP:g} s, "
          f"NEWTON = {workload.NEWTON:g} (fitted to these rows)\n")
    print("| scene | steps × unknowns | estimated (s) | measured (s) | measured / estimated |")
    print("|---|---|---|---|---|")
    for label, data in CASES.items():
        scene = Scene(data, label)
        steps, unknowns = workload.count(data)
        estimate = workload.seconds(data)
        start = time.perf_counter()
        run(scene)
        measured = time.perf_counter() - start
        print(f"| {label} | {steps} × {unknowns} | {estimate:.3g} | {measured:.3g} | "
              f"{measured / estimate:.2f} |", flush=True)


if __name__ == "__main__":
    main()
