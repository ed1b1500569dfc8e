"""Fair grading of notebook 15's Exercises 15.2-15.5, part by part (15.1 is graded in
``test_grading_variants.py``): for each, a right answer written differently from the solution gets
full marks and plausible wrong answers lose points, each failed part saying what was checked.

Every sweep of the notebook runs here in this process (``workers=0``, no progress bar): the same
bits as on the Dask cluster of §2 (the notebook's A.2 asserts it), without a cluster to start.
Among the wrong answers: 15.2 read from the middle's concentration instead of the top's rise, or
interpolated linearly rather than log-log; 15.3 with the storage's ratio not logged, or the
settle time's secant taken to 298 K; 15.4 with the strip's ions spread over the rest of the layer,
or the strip's edge set to its width; 15.5 fitted against the step count instead of the step
size, or the space rate read from the 160-step runs (the floor of the time error).
"""
import matplotlib
import pytest

matplotlib.use("agg")

import hydrolab.sweep as sweeps                                   # noqa: E402
from variants import assert_fair, cases, grade, one_mistake, solution   # noqa: E402

pytestmark = pytest.mark.xdist_group("notebook-15_parameter_sweeps")

STEM = "15_parameter_sweeps"
S2, S3, S4, S5 = (solution(STEM, f"ex-15-{k}")[0] for k in (2, 3, 4, 5))

ANSWERS = {
    "ex-15-2": {
        "right": ["d = (abs(u_top.sel(model=\"finite-strain\") - u_top.sel(model=\"linear\")).max(\"time\")\n"
                  "     / abs(u_top.sel(model=\"linear\")).max(\"time\")).values\n"
                  "j = int(np.argmax(d >= 0.01))                              # the first bath at or above 1 %\n"
                  "w = np.log(0.01 / d[j - 1]) / np.log(d[j] / d[j - 1])\n"
                  "ex15_2_load = loads[j - 1] * (loads[j] / loads[j - 1]) ** w   # log-log, by hand\n"],
        "wrong": [one_mistake(S2, ('probe_diff["linear vs rung 2"][0]', 'probe_diff["linear vs rung 2"][1]')),
                  one_mistake(S2, ("validity.crossing(loads, du_r2, 0.01)",
                                   "float(np.interp(0.01, du_r2, loads))            # linear, not log-log"))]},
    "ex-15-3": {
        "right": ["import sympy as sp\n"
                  "S_hot, S_cold = (Material(T=T).storage(Material(T=T).oedometric) for T in (373.0, 273.0))\n"
                  "ex15_3_grows = S_hot > S_cold                              # a numpy bool\n"
                  "ex15_3_predicted = sp.log(sp.Float(S_hot) / sp.Float(S_cold)) / sp.log(sp.Rational(373, 273))\n"
                  "ex15_3_ds = sweeps.run(dataclasses.replace(\n"
                  "    sensitivity_file, store=str(TMP / \"temperature_b.zarr\"),\n"
                  "    parameters=(Parameter(\"material.T\", (273, 298, 373)),)), workers=0, progress=False).load()\n"
                  "t_ = ex15_3_ds[\"settle_S3_c\"]\n"
                  "ex15_3_measured = np.polyfit(np.log([273.0, 373.0]),\n"
                  "                             np.log(t_.sel(material_T=[273, 373]).values), 1)[0]\n"],
        "wrong": [one_mistake(S3, ("ex15_3_predicted = float(np.log(", "ex15_3_predicted = float((")),
                  one_mistake(S3, ("settle_T[-1] / settle_T[0]", "settle_T[1] / settle_T[0]"))]},
    "ex-15-4": {
        "right": ["ex15_4_widths = np.geomspace(0.55e-3, 2.2e-3, 3)              # doubling widths, in metres\n"
                  "ex15_4_predicted = [441.0 * w / 11e-3 for w in ex15_4_widths]\n"
                  "ex15_4_ds = sweeps.run(dataclasses.replace(\n"
                  "    sensitivity_file, store=str(TMP / \"strips_b.zarr\"), outputs=(Output(\"final\", \"S3\"),),\n"
                  "    parameters=(Parameter(\"initial.boxes[0].box[0]\", tuple(11e-3 - w for w in ex15_4_widths)),)),\n"
                  "    workers=0, progress=False).load()\n"
                  "ex15_4_measured = list(ex15_4_ds[\"final_S3_c\"].values)\n"],
        "wrong": [one_mistake(S4, ("441.0 * ex15_4_widths / 11e-3", "441.0 * ex15_4_widths / (11e-3 - ex15_4_widths)")),
                  one_mistake(S4, ("tuple(11e-3 - ex15_4_widths)", "tuple(ex15_4_widths)"),
                              ('"strips.zarr"', '"strips_edge.zarr"'))]},
    "ex-15-5": {
        "right": ["e_t = mandel[\"error_plate\"].isel(geometry_nx=-1).values\n"
                  "e_h = fine[\"error_plate\"].isel(time_n_steps=0).values\n"
                  "ex15_5_rate_t = -np.polyfit(np.log(mandel[\"time_n_steps\"].values), np.log(e_t), 1)[0]\n"
                  "ex15_5_rate_h = -np.polyfit(np.log(fine[\"geometry_nx\"].values), np.log(e_h), 1)[0]\n"],
        "wrong": [one_mistake(S5, ('1 / mandel["time_n_steps"].values', 'mandel["time_n_steps"].values')),
                  one_mistake(S5, ('fine["error_plate"].sel(time_n_steps=640)',
                                   'mandel["error_plate"].sel(time_n_steps=160)'))]},
}

_GRADED = {}


def graded():
    """The variants graded once per session, every sweep in this process."""
    if not _GRADED:
        run = sweeps.run

        def serial(sweep, *args, **kwargs):
            return run(sweep, *args, **{**kwargs, "workers": 0, "progress": False})

        sweeps.run = serial
        try:
            _GRADED.update(grade(STEM, ANSWERS))
        finally:
            sweeps.run = run
    return _GRADED


@pytest.mark.parametrize("stem, exercise, kind, j", cases(STEM, ANSWERS))
def test_variant_graded_fairly(stem, exercise, kind, j):
    assert_fair(graded()[exercise, kind, j], kind)


def test_every_exercise_has_variants():
    import nbformat

    from variants import NOTEBOOKS, grade_id
    nb = nbformat.read(NOTEBOOKS / f"{STEM}.ipynb", as_version=4)
    exercises = {grade_id(c).rsplit("-", 1)[0] for c in nb.cells if grade_id(c).endswith("-test")}
    assert exercises - {"ex-15-1"} == set(ANSWERS)        # 15.1: tests/test_grading_variants.py
    assert all(len(v["right"]) >= 1 and len(v["wrong"]) >= 2 for v in ANSWERS.values())
