"""hydrolab: chemo-mechanical coupling of hydrogels (Yang, Liu & Meng), derived, solved, verified."""
from .material import Material, CONVENTIONS

__all__ = ["Material", "CONVENTIONS"]
__version__ = "0.1.0"
