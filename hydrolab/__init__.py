"""hydrolab: chemo-mechanical coupling of hydrogels (Yang, Liu & Meng), derived, solved, verified."""
from .model import CONVENTIONS, Material

__all__ = ["Material", "CONVENTIONS"]
__version__ = "0.1.0"
