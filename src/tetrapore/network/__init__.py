"""Step 2 of the pipeline: the pore network of the regular triangulation."""

from tetrapore.network.entry_radius import ThroatEntry, entry_radius
from tetrapore.network.network import SIGMA_WATER_AIR, WALLS, PoreNetwork, wall_bit

__all__ = ["SIGMA_WATER_AIR", "WALLS", "PoreNetwork", "ThroatEntry", "entry_radius", "wall_bit"]
