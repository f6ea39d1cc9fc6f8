"""Step 2 of the pipeline: the pore network of the regular triangulation."""

from tetrapore.network.network import SIGMA_WATER_AIR, WALLS, PoreNetwork, wall_bit

__all__ = ["SIGMA_WATER_AIR", "WALLS", "PoreNetwork", "wall_bit"]
