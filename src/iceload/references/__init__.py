"""Engineering reference ice loads (ISO 19906, Korzhavin/IEC) for comparison with results."""
from .crushing import iso19906_crushing, iso19906_range, korzhavin_crushing

__all__ = ["iso19906_crushing", "iso19906_range", "korzhavin_crushing"]
