"""Post-processing: fields at points, probes, norms and rates, conserved quantities."""
from .conserved import energy, ion_content, reaction
from .fields import ion_flux, strain, stress
from .norms import fit_rate, l2_error, l2_norm
from .probes import interpolate, locate

__all__ = ["energy", "fit_rate", "interpolate", "ion_content", "ion_flux", "l2_error",
           "l2_norm", "locate", "reaction", "strain", "stress"]
