"""Manufactured solution of the full coupled 2D system: measured rates within 0.15 of theory,
from log–log fits over 3 (space) and 4 (time) refinements."""
import pytest

from hydrolab.verify2d import THEORY_SPACE, THEORY_TIME, spatial_study, time_study


SPACE_CASES = ([(el, conv, "strain") for el in sorted(THEORY_SPACE) for conv in ("swelling", "printed")]
               + [(el, "swelling", "stress") for el in ("q4", "q9")])


@pytest.mark.parametrize("element, convention, plane", SPACE_CASES)
def test_spatial_rates(element, convention, plane):
    s = spatial_study(element, convention, plane)
    assert abs(s["rate_u"] - THEORY_SPACE[element]) <= 0.15
    assert abs(s["rate_c"] - THEORY_SPACE[element]) <= 0.15


@pytest.mark.parametrize("convention", ["swelling", "printed"])
@pytest.mark.parametrize("scheme", sorted(THEORY_TIME))
def test_time_rates(scheme, convention):
    s = time_study(scheme, convention)
    assert abs(s["rate_u"] - THEORY_TIME[scheme]) <= 0.15
    assert abs(s["rate_c"] - THEORY_TIME[scheme]) <= 0.15
