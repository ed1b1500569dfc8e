"""The stability slider's callback (hydrolab.course.stability_view), called as the slider calls
it: the first step from rest undershoots just below the derived bound and not just above it,
for every θ and capacity; Crank–Nicolson's large steps overshoot, backward Euler's do not."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402

from hydrolab.course import stability_view as sv  # noqa: E402
from hydrolab.model import Material  # noqa: E402

ROUND_OFF = 1e-14          # undershoot measured in units of c_b


@pytest.mark.parametrize("capacity", ["consistent", "lumped"])
@pytest.mark.parametrize("theta", [1.0, 0.75, 0.5])
def test_the_undershoot_appears_at_the_bound(theta, capacity):
    m = Material()
    a = -m.chi * m.RTc0 / m.oedometric                  # the coupling's share of the capacity
    expected = ((1 / 6 if capacity == "consistent" else 0.0) + a / 4) / theta
    bound = sv.run(1.0, theta, capacity)["bound_ratio"]
    assert bound == pytest.approx(expected, rel=1e-12)
    assert sv.run(0.9 * bound, theta, capacity)["first_undershoot"] > 1e-4
    above = sv.run(1.1 * bound, theta, capacity)
    assert above["first_undershoot"] <= ROUND_OFF and above["undershoot"] <= ROUND_OFF


def test_large_crank_nicolson_steps_overshoot_and_backward_euler_steps_do_not():
    assert sv.run(10.0, 0.5)["overshoot"] > 1e-3
    be = sv.run(10.0, 1.0)
    assert be["overshoot"] <= ROUND_OFF and be["undershoot"] <= ROUND_OFF


def test_draw_names_the_side_of_the_bound():
    fig, ax = plt.subplots()
    r = sv.draw(ax, 0.1, 1.0, "consistent")
    assert "below the bound" in ax.get_title() and len(ax.lines) == 6 and r["undershoot"] > 0
    plt.close(fig)


def test_a_bad_ratio_is_named():
    with pytest.raises(ValueError, match="ratio = -1.0 is out of range"):
        sv.run(-1.0)
