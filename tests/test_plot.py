"""The course's plotting helpers (``hydrolab.course.plot``)."""
import numpy as np


def test_histories_on_a_log_axis_draw_t0_apart_and_unjoined():
    """t = 0 has no place on a log axis: the lines start at the first positive time and the
    initial value is an open marker of the line's colour, not joined to it (a line from a
    clamped t = 0 drew a kink that is not in the solution, as Fig. 13 of notebook 09 did)."""
    import matplotlib
    matplotlib.use("agg")
    import matplotlib.pyplot as plt
    from hydrolab.course import plot
    fig, ax = plt.subplots()
    t, v = np.array([0.0, 10.0, 100.0, 1000.0]), np.array([5.0, 1.0, 2.0, 3.0])
    plot.histories(ax, t, {"S1": v}, "c")
    lines = ax.get_lines()
    curve = next(line for line in lines if line.get_label() == "S1")
    assert list(curve.get_xdata()) == [10.0, 100.0, 1000.0] and list(curve.get_ydata()) == [1.0, 2.0, 3.0]
    start = [line for line in lines if list(line.get_ydata()) == [5.0]]
    assert len(start) == 1 and start[0].get_linestyle() == "None"
    assert start[0].get_xdata()[0] < 10.0 and start[0].get_color() == curve.get_color()
    plt.close(fig)
    fig, ax = plt.subplots()                     # a linear axis keeps t = 0 on the line
    plot.histories(ax, t, {"S1": v}, "c", logx=False)
    assert list(ax.get_lines()[0].get_xdata()) == list(t)
    plt.close(fig)


def test_the_course_style_shows_a_warning_without_the_kernels_file():
    import warnings
    from hydrolab.course import style
    from hydrolab.solve import MonotonicityWarning
    before = warnings.formatwarning
    try:
        style.use()
        shown = warnings.formatwarning("dt = 1 s is below 2 s", MonotonicityWarning,
                                       "/tmp/ipykernel_1/123.py", 9, "states = run()")
    finally:
        warnings.formatwarning = before
    assert shown == "MonotonicityWarning: dt = 1 s is below 2 s\n"


def test_no_stored_notebook_output_shows_a_kernels_temporary_file():
    """What the book and a student see in the stored outputs: warnings as one line (the course
    style), never the path of the kernel's temporary cell file and the line that raised it."""
    import json
    from pathlib import Path
    for path in sorted((Path(__file__).resolve().parent.parent / "notebooks").glob("*.ipynb")):
        for cell in json.loads(path.read_text())["cells"]:
            for out in cell.get("outputs", []):
                if out.get("name") == "stderr":
                    assert "ipykernel_" not in "".join(out["text"]), path.name
