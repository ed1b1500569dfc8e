"""A choice the code makes in several places is made from one constant: the size up to which
dense linear algebra is used (a solve, the well-posedness eigenvalue) and the default time
scheme (``integrate``, a scene without ``time.scheme``, the sliders)."""
import ast
import inspect
from pathlib import Path

import pages

import pytest

from hydrolab import sizes
from hydrolab.solve import integrate
from hydrolab.solve.stepping import DEFAULT_SCHEME

ROOT = Path(__file__).resolve().parent.parent / "hydrolab"


def _assigned(name: str) -> list[str]:
    out = []
    for path in sorted(ROOT.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.Assign, ast.AnnAssign)):
                targets = node.targets if isinstance(node, ast.Assign) else [node.target]
                out += [str(path.relative_to(ROOT)) for t in targets
                        if isinstance(t, ast.Name) and t.id == name]
    return out


@pytest.mark.parametrize("name", ["DENSE_UP_TO", "PARDISO_FROM"])
def test_a_size_threshold_has_one_home(name):
    assert _assigned(name) == ["sizes.py"]


def test_the_default_scheme_is_one():
    from hydrolab.course.examples import load
    from hydrolab.course.interactive import Settings
    from hydrolab.io import Scene
    assert inspect.signature(integrate).parameters["scheme"].default == DEFAULT_SCHEME
    assert Settings().scheme == DEFAULT_SCHEME
    data = load("example2_reduced_1d").data
    data["time"].pop("scheme")
    assert Scene(data, "no-scheme.toml").integrator_options()["scheme"] == DEFAULT_SCHEME


def test_well_posedness_dense_and_lanczos_agree_at_the_threshold(monkeypatch):
    """The printed storage s_h of one plate by both paths (dense eigh; Lanczos), to the
    Lanczos tolerance 1e-8: the threshold moves cost, never the answer."""
    import hydrolab.problem.wellposed as wp
    from hydrolab.fem.elements import get
    from hydrolab.mesh import rectangle
    from hydrolab.model import Material
    from hydrolab.problem import Dirichlet, Problem
    m = Material(convention="printed", c0=100.0)
    p = Problem(rectangle(1.0, 1.0, 13, 13), get("q4"), m,
                (Dirichlet("ux", "left", 0.0), Dirichlet("uy", "bottom", 0.0), Dirichlet("c", "top", 0.0)),
                (), (), 0.0, "strain")
    assert p.blocks.X.shape[0] == 196 <= sizes.DENSE_UP_TO        # dense by default
    _, _, capacity = p.case.factors(m)
    args = (p.blocks, p.fixed_displacement_dofs(), m.RTc0, capacity)
    dense = wp.discrete_storage(*args)
    monkeypatch.setattr(wp, "DENSE_UP_TO", 0)
    lanczos = wp.discrete_storage(*args)
    assert 0 < dense < capacity and abs(dense - lanczos) <= 1e-8 * capacity


def test_the_architecture_page_quotes_the_sizes():
    text = pages.text("architecture")
    assert f"dense up to {sizes.DENSE_UP_TO} unknowns" in text
    assert f"PARDISO from\n              {sizes.PARDISO_FROM:,}".replace(",", " ") in text
