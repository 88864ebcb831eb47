from .brute_force import brute_force_pairs
from .cell_list import build_cell_list
from .verlet import NeighborList, VerletSearch, build_csr

__all__ = ["NeighborList", "VerletSearch", "brute_force_pairs", "build_cell_list", "build_csr"]
