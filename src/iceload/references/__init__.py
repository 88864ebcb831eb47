"""Engineering reference ice loads (ISO 19906, Korzhavin/IEC, Croasdale, Ralston)."""
from .bending import croasdale_breaking, ralston_breaking
from .crushing import iso19906_crushing, iso19906_range, korzhavin_crushing

__all__ = ["croasdale_breaking", "ralston_breaking", "iso19906_crushing", "iso19906_range", "korzhavin_crushing"]
