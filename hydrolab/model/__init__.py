"""The model: the hydrogel's material constants and the constitutive cases (how a 3D law
becomes a 1D or 2D one)."""
from .constitutive import CASES, Case, case_for
from .material import CONVENTIONS, Material

__all__ = ["CASES", "CONVENTIONS", "Case", "Material", "case_for"]
