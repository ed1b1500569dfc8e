"""The sketch of a scene's conditions (notebook 00) marks what the scene file says, read
independently from the file's tables."""
import matplotlib
import numpy as np
import pytest

matplotlib.use("agg")

from hydrolab.course import scene_sketch  # noqa: E402
from hydrolab.course.examples import load  # noqa: E402

EXAMPLES = ["example1_free_swelling", "example2_constrained_ends", "example3_traction",
            "example4_symmetric_load"]


@pytest.mark.parametrize("name", EXAMPLES)
def test_the_sketch_marks_every_condition_of_the_scene_file_and_nothing_else(name):
    import matplotlib.pyplot as plt
    sc = load(name)
    mesh, data = sc.problem.mesh, sc.data
    fig, ax = plt.subplots()
    marks = scene_sketch.sketch(ax, sc.problem, name)
    held = lambda field: sorted({int(n) for d in data.get("dirichlet", []) if d["field"] == field
                                 for n in mesh.boundaries[d["boundary"]]})
    assert marks["ux"].tolist() == held("ux") and marks["uy"].tolist() == held("uy")
    sides = lambda key, field=None: sorted(
        tuple(sorted(f[:2])) for d in data.get(key, []) if field is None or d["field"] == field
        for f in mesh.facets.get(d["boundary"], []))
    assert sorted(tuple(sorted(f)) for f in marks["c"]) == sides("dirichlet", "c")
    assert sorted(tuple(sorted(f)) for f in marks["load"]) == sides("traction")
    assert marks["shaded"] == ("initial" in data)           # Example 4 starts with loaded ends
    plt.close(fig)


def test_a_sketch_of_a_line_is_refused_by_name():
    from hydrolab.errors import InputError
    from hydrolab.problem import layer
    with pytest.raises(InputError, match="mesh dim = 1 is out of range for a scene sketch"):
        scene_sketch.drawn(layer())


def test_the_examples_differ_where_the_paper_says():
    """Example 1 in a bath on three sides and clamped below, 2 on top and bottom between
    rollers, 3 in the bath with a load on its top, 4 closed with no face in a bath."""
    faces = {}
    for name in EXAMPLES:
        sc = load(name)
        faces[name] = sorted(d["boundary"] for d in sc.data["dirichlet"] if d["field"] == "c")
    assert faces == {"example1_free_swelling": ["left", "right", "top"],
                     "example2_constrained_ends": ["bottom", "top"],
                     "example3_traction": ["left", "right", "top"],
                     "example4_symmetric_load": []}
