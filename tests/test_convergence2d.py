"""Manufactured solution of the full coupled 2D system: measured rates within 0.15 of theory,
from log–log fits over 3 (space) and 4 (time) refinements.

The manufactured data are derived from the 3D law and the material's constants alone, so the
plane-stress cases also test the plane-stress reduction of :mod:`hydrolab.model.constitutive` (λ*, β and
the capacity factor): a wrong coefficient there leaves an O(1) modelling error that stops the
convergence.
"""
from pathlib import Path

from pages import flat

import pytest

from hydrolab.fem.elements import CELLS

from hydrolab.verify import THEORY_TIME, plane_spatial_study, plane_time_study, theory_space

ELEMENTS = CELLS[2]


SPACE_CASES = ([(el, conv, "strain") for el in ELEMENTS for conv in ("swelling", "printed")]
               + [(el, "swelling", "stress") for el in ("q4", "q9")] + [("q4", "printed", "stress")])
# both conventions in plane strain, plane stress once ("printed" in plane stress fits BDF2 at
# 2.14 over these steps, too near the bound of 0.15 to be a robust test; the space cases have it)
TIME_CASES = [("swelling", "strain"), ("printed", "strain"), ("swelling", "stress")]


@pytest.mark.parametrize("element, convention, plane", SPACE_CASES)
def test_spatial_rates(element, convention, plane):
    s = plane_spatial_study(element, convention, plane)
    assert abs(s["rate_u"] - theory_space(element)) <= 0.15
    assert abs(s["rate_c"] - theory_space(element)) <= 0.15
    if (element, convention, plane) == ("q8", "swelling", "strain"):      # the architecture page's figures
        readme = flat("architecture")
        assert f"{s['rate_u']:.2f} for u and {s['rate_c']:.2f} for c in plane strain" in readme


@pytest.mark.parametrize("convention, plane", TIME_CASES)
@pytest.mark.parametrize("scheme", sorted(THEORY_TIME))
def test_time_rates(scheme, convention, plane):
    s = plane_time_study(scheme, convention, plane=plane)
    assert abs(s["rate_u"] - THEORY_TIME[scheme]) <= 0.15
    assert abs(s["rate_c"] - THEORY_TIME[scheme]) <= 0.15


def test_the_quadratic_spatial_study_keeps_the_time_error_under_a_tenth():
    """The studies' own promise for their default step count on quadratic cells (400 BDF2
    steps): doubling the steps moves the finest (16 × 16) Q9 errors by less than a tenth of
    them (about 1 % measured against 3200 steps; 200 steps would move c's by about 17 %)."""
    default = plane_spatial_study("q9", sizes=(8, 16))
    doubled = plane_spatial_study("q9", sizes=(8, 16), n_steps=800)
    for field in ("err_u", "err_c"):
        assert abs(default[field][-1] - doubled[field][-1]) <= 0.1 * doubled[field][-1], field
