"""Measured rates from log–log fits over 4 refinements, each within 0.15 of theory."""
import pytest

from hydrolab.verify import THEORY_SPACE, THEORY_TIME, spatial_study, time_study

CASES = [(name, conv) for conv in ("swelling", "printed") for name in ("concentration", "traction")]


@pytest.mark.parametrize("name, convention", CASES)
@pytest.mark.parametrize("element", sorted(THEORY_SPACE))
def test_spatial_rates(element, name, convention):
    s = spatial_study(element, name, convention)
    assert abs(s["rate_c"] - THEORY_SPACE[element]) <= 0.15
    assert abs(s["rate_u"] - THEORY_SPACE[element]) <= 0.15


@pytest.mark.parametrize("name, convention", CASES)
@pytest.mark.parametrize("scheme", sorted(THEORY_TIME))
def test_time_rates(scheme, name, convention):
    s = time_study(scheme, name, convention)
    assert abs(s["rate_c"] - THEORY_TIME[scheme]) <= 0.15
