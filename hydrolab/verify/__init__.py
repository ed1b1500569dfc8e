"""Verification: exact series, manufactured solutions, convergence studies and the atlas of
hard cases.  ``hydrolab verify`` prints the 1D table (see :mod:`hydrolab.cli`)."""
from . import analytic
from .cases import Case
from .manufactured import line_case, nodal_errors, plane_case
from .studies import (THEORY_TIME, errors, layer_spatial_study, layer_time_study,
                      membrane_case, plane_spatial_study, plane_time_study, series_case, spatial_study,
                      theory_space, time_study)

__all__ = ["Case", "THEORY_TIME", "analytic", "errors", "layer_spatial_study",
           "layer_time_study", "line_case", "membrane_case", "nodal_errors", "plane_case", "plane_spatial_study",
           "plane_time_study", "series_case", "spatial_study", "theory_space", "time_study"]
