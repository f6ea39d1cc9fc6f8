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
from tetrapore.network.openpnm import OpenPNMNetwork, from_openpnm

__all__ = [
    "FORMAT_VERSION",
    "SIGMA_WATER_AIR",
    "WALLS",
    "NetworkFileError",
    "OpenPNMNetwork",
    "PoreNetwork",
    "ThroatEntry",
    "entry_radius",
    "from_openpnm",
    "wall_bit",
]
