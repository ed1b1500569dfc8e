"""The verification gallery: Terzaghi (1D and 2D), Mandel (structured and distorted meshes),
Cryer's sphere and the cylinder between rigid plates against their series, with rates in
space and time; exact drained and undrained states; both conventions and the refusal.

Rates are fitted over three resolutions; the theory is 2 for Q4 and line2 nodal values in
space (order + 1) and 2 for BDF2 in time; tolerances ±0.25 (pre-asymptotic meshes of 8 cells)."""
from pathlib import Path

import numpy as np
import pytest

from hydrolab.fem.elements import CELLS, get

from hydrolab import Material
from hydrolab.io.scene import Scene
from hydrolab.mesh import quarter_disc
from hydrolab.post import fit_rate
from hydrolab.problem import Dirichlet, Pressure, Problem, step
from hydrolab.solve import integrate
from hydrolab.verify.gallery import benchmarks, terzaghi
from hydrolab.verify.gallery.measure import SCENES, peak, scene

RATE_TOL = 0.25
PAGE = Path(__file__).resolve().parent.parent / "docs" / "gallery.md"   # its table and sentences


def rate(errors, sizes):
    return fit_rate(sizes, errors)


def readme_row(scene_name: str) -> dict:
    """The gallery page's table row of ``scene_name``: the quoted space and time errors
    (texts like "5.4e-3") and rates."""
    for line in PAGE.read_text().splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) == 7 and f"`{scene_name}`" in cells[1]:
            errors = lambda text: [e.strip() for e in text.split("(")[0].split(",")]
            return {"space": errors(cells[3]), "space_rate": cells[4],
                    "time": errors(cells[5]), "time_rate": cells[6]}
    raise AssertionError(f"no row of the gallery page names {scene_name}")


def sci(value: float) -> str:
    """``value`` with two significant digits as the gallery page writes it: 5.4e-3."""
    mantissa, exponent = f"{value:.1e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def assert_quoted(scene_name: str, kind: str, errors, measured_rate) -> None:
    """The gallery page quotes these errors (two digits) and this rate (two decimals)."""
    row = readme_row(scene_name)
    assert [sci(e) for e in errors] == row[kind], (scene_name, kind, errors)
    assert f"{measured_rate:.2f}" == row[f"{kind}_rate"], (scene_name, kind, measured_rate)


@pytest.mark.parametrize("case, element", [("terzaghi_1d", "line2"), ("terzaghi_2d", "q4")])
def test_terzaghi_space_and_time_rates(case, element):
    space = [terzaghi.errors(case, n, 320, element=element) for n in (4, 8, 16)]
    for key in ("c", "u"):
        assert abs(rate([e[key] for e in space], [1 / 4, 1 / 8, 1 / 16]) - 2.0) <= RATE_TOL, key
    time = [terzaghi.errors(case, 32, n, element=element) for n in (20, 40, 80)]
    assert abs(rate([e["c"] for e in time], [1 / 20, 1 / 40, 1 / 80]) - 2.0) <= RATE_TOL
    c_space, c_time = [e["c"] for e in space], [e["c"] for e in time]
    assert_quoted("gallery_terzaghi_1d", "space", c_space, rate(c_space, [1 / 4, 1 / 8, 1 / 16]))
    assert_quoted("gallery_terzaghi_1d", "time", c_time, rate(c_time, [1 / 20, 1 / 40, 1 / 80]))
    assert space[-1]["c_0"] == pytest.approx(space[-1]["c_i"], rel=1e-3)       # undrained at 0+


def test_terzaghi_2d_column_is_the_1d_layer():
    one, two = terzaghi.errors("terzaghi_1d", 8, 40, element="line2"), terzaghi.errors("terzaghi_2d", 8, 40, element="q4")
    assert one["c"] == pytest.approx(two["c"], rel=1e-8) and one["u"] == pytest.approx(two["u"], rel=1e-8)


@pytest.mark.parametrize("convention", ["swelling", "printed"])
def test_terzaghi_both_conventions_match_the_series(convention):
    e = terzaghi.errors("terzaghi_1d", 16, 160, convention)
    assert e["c"] < 2e-3 and e["u"] < 6e-3


MANDEL_SPACE = {"mandel": [dict(nx=n) for n in (8, 16, 32)],
                "mandel_distorted": [dict(nx=n, ny=n // 2) for n in (8, 16, 32)],
                "cryer": [dict(n=n) for n in (4, 8, 16)],
                "cylinder": [dict(nx=n) for n in (8, 16, 32)]}


@pytest.mark.parametrize("case", benchmarks.CASES)
def test_space_rates_against_the_series(case):
    """Centre c and plate settlement converge at the Q4 rate; 640 BDF2 steps keep the time
    error below a tenth of the finest spatial error."""
    runs = [benchmarks.errors(case, g, 640) for g in MANDEL_SPACE[case]]
    sizes = [1, 1 / 2, 1 / 4]
    assert abs(rate([e["c"] for e in runs], sizes) - 2.0) <= RATE_TOL, [e["c"] for e in runs]
    assert_quoted(f"gallery_{case}", "space", [e["c"] for e in runs], rate([e["c"] for e in runs], sizes))
    if "plate" in runs[0]:
        assert abs(rate([e["plate"] for e in runs], sizes) - 2.0) <= RATE_TOL


@pytest.mark.parametrize("case, geometry", [("mandel", dict(nx=32)), ("mandel_distorted", dict(nx=32, ny=16)),
                                            ("cryer", dict(n=8, element="q9")),
                                            ("cylinder", dict(nx=16, element="q9"))])
def test_time_rates_against_the_series(case, geometry):
    runs = [benchmarks.errors(case, geometry, n) for n in (20, 40, 80)]
    errors = [e["c"] for e in runs]
    assert abs(rate(errors, [1 / 20, 1 / 40, 1 / 80]) - 2.0) <= RATE_TOL, errors
    assert_quoted(f"gallery_{case}", "time", errors, rate(errors, [1 / 20, 1 / 40, 1 / 80]))


OVERSHOOT_MESHES = {"mandel": (dict(nx=16), dict(nx=32)),
                    "mandel_distorted": (dict(nx=16, ny=8), dict(nx=32, ny=16)),
                    "cryer": (dict(n=8), dict(n=16)), "cylinder": (dict(nx=16), dict(nx=32))}


@pytest.mark.parametrize("case", benchmarks.CASES)
def test_the_centre_overshoot_converges_to_the_series(case):
    """The Mandel–Cryer peak of the centre c: its value and its time converge to the series'
    (a second-order method: their errors fall by 4 on halving h, here asked to fall by at
    least 2.5), and on the finer mesh the value is within 0.5 % (160 BDF2 steps)."""
    runs = [benchmarks.errors(case, g, 160) for g in OVERSHOOT_MESHES[case]]
    v_ex, t_ex = runs[0]["peak_exact"]
    dv = [abs(e["peak"][0] - v_ex) for e in runs]
    dt = [abs(e["peak"][1] - t_ex) for e in runs]
    assert runs[1]["ratio"] > 1.04 and runs[1]["peak"][0] > runs[1]["c_0"]
    assert dv[1] < dv[0] / 2.5 and dt[1] < dt[0] / 2.5, (dv, dt)
    assert dv[1] <= 5e-3 * v_ex


@pytest.mark.parametrize("case", ["mandel", "cryer", "cylinder"])
def test_printed_convention_matches_its_series_without_an_overshoot(case):
    e = benchmarks.errors(case, None, 160, "printed")
    assert e["ratio"] == 1.0 and e["c"] < 2e-2


def test_printed_beyond_the_bound_is_refused_by_the_code_and_by_the_series():
    """With c0 = 200 mol/m³, RT c0 = 0.50 MPa exceeds the 3D bulk modulus K = 0.45 MPa: the
    sphere and the cylinder are ill posed (a backward diffusion) and both refuse; Mandel's
    plane-strain specimen (λ + μ = 0.61 MPa) is still well posed."""
    data = scene("cryer").data
    data["material"] = dict(data["material"], convention="printed", c0=200.0)
    with pytest.raises(ValueError, match="ill-posed"):
        Scene(data, "cryer_printed")
    from hydrolab.verify.poroelastic import Biot, Cryer
    with pytest.raises(ValueError):
        Cryer(Biot.from_material(Material(convention="printed", c0=200.0)), 1e-3, 1e4)
    mandel = scene("mandel").data
    mandel["material"] = dict(mandel["material"], convention="printed", c0=200.0)
    Scene(mandel, "mandel_printed")                                   # accepted


@pytest.mark.parametrize("element", CELLS[2])
def test_sphere_under_pressure_is_exact_drained_and_undrained(element):
    """Uniform pressure P on a polygonal (or isoparametric) quarter disc: σ = −P I is exact on
    any shape, so u = −P x/(3K) drained and u = −P x/(3K_u), c = B P / RT undrained (a closed
    sphere at 0+), on every element, to round-off."""
    m, P = Material(), 1e4
    mesh = quarter_disc(1e-3, 4, element)
    held = (Dirichlet("ux", "axis", 0.0), Dirichlet("uy", "equator", 0.0))
    drained = Problem(mesh, get(element), m, plane="axisymmetric", pressures=(Pressure("surface", P),),
                      dirichlet=held + (Dirichlet("c", "surface", 0.0),))
    s = list(integrate(drained, [0.0, 1.0]))[0][1]
    assert np.abs(s.u + P / (3 * m.bulk) * mesh.nodes).max() <= 1e-12 * P / m.bulk * 1e-3
    closed = Problem(mesh, get(element), m, plane="axisymmetric", dirichlet=held,
                     pressures=(Pressure("surface", step(P)),))
    s = list(integrate(closed, [0.0, 1.0]))[0][1]
    k_u = m.bulk + m.RTc0
    assert np.allclose(s.c, m.RTc0 / k_u * P / m.RT, rtol=1e-12, atol=0)
    assert np.abs(s.u + P / (3 * k_u) * mesh.nodes).max() <= 1e-12 * P / k_u * 1e-3


def test_peak_refines_the_sampled_maximum():
    t = np.geomspace(1.0, 1e3, 31)
    v = 1.0 - (np.log(t) - np.log(50.0)) ** 2
    value, time = peak(t, v)
    assert value == pytest.approx(1.0, rel=1e-12) and time == pytest.approx(50.0, rel=1e-9)


def test_every_gallery_scene_is_shipped_and_loads():
    names = sorted(p.stem for p in SCENES.glob("gallery_*.toml"))
    assert names == ["gallery_cryer", "gallery_cylinder", "gallery_mandel", "gallery_mandel_distorted",
                     "gallery_terzaghi_1d", "gallery_terzaghi_2d"]
    for name in names:
        Scene.from_toml(SCENES / f"{name}.toml")


def test_the_readme_quotes_the_series_overshoots():
    """The gallery page's overshoot sentence: each series peak (value, ratio, undrained c, time) as
    the series computes it, to the digits quoted."""
    from hydrolab.verify.poroelastic import overshoot, pressure_sign
    text = " ".join(PAGE.read_text().split())
    for case in ("mandel", "cryer", "cylinder"):
        sc = scene(case)
        s, m = benchmarks.series(sc), sc.problem.material
        top = overshoot(s)
        c_0 = s.p0 * pressure_sign(m) / m.RT
        for value, digits in ((top.ratio * c_0, 4), (top.ratio, 4), (c_0, 4), (top.time, 1)):
            assert f"{value:.{digits}f}" in text, (case, value)
