"""Measured rates from log–log fits over 4 refinements, each within 0.15 of theory."""
import pytest

from hydrolab.verify import THEORY_TIME, layer_spatial_study, layer_time_study, theory_space

CASES = [(name, conv) for conv in ("swelling", "printed") for name in ("concentration", "traction")]


@pytest.mark.parametrize("name, convention", CASES)
@pytest.mark.parametrize("element", ["line2", "line3"])
def test_spatial_rates(element, name, convention):
    s = layer_spatial_study(element, name, convention)
    assert abs(s["rate_c"] - theory_space(element)) <= 0.15
    assert abs(s["rate_u"] - theory_space(element)) <= 0.15


@pytest.mark.parametrize("name, convention", CASES)
@pytest.mark.parametrize("scheme", sorted(THEORY_TIME))
def test_time_rates(scheme, name, convention):
    s = layer_time_study(scheme, name, convention)
    assert abs(s["rate_c"] - THEORY_TIME[scheme]) <= 0.15
