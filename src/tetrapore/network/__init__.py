"""Step 2 of the pipeline: the pore network of the regular triangulation."""

from tetrapore.network._entry_radius import ThroatEntry, entry_radius
from tetrapore.network.network import (
    FORMAT_VERSION,
    SIGMA_WATER_AIR,
    WALLS,
    NetworkFileError,
    PoreNetwork,
    wall_bit,
)

__all__ = [
    "FORMAT_VERSION",
    "SIGMA_WATER_AIR",
    "WALLS",
    "NetworkFileError",
    "PoreNetwork",
    "ThroatEntry",
    "entry_radius",
    "wall_bit",
]
