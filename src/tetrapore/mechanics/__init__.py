"""Capillary mechanics (issue 11): forces and stress of the fluids on the grains, a_nw.

After the displacement step: a phase state (any, e.g. `DrainageResult.state_at`)
at its pore pressures loads the grains and the walls.

- `capillary_forces`: the loads of a displacement result at a capillary
  pressure on its path;
- `capillary_loads`: the same from a network, a state and pore pressures
  (what a coupled DEM loop has at each step);
- `capillary_path`: chi, stress and a_nw along a displacement path;
- `pendular_rings`: toroidal liquid bridges between two spheres at a Pc;
- `coupled_drainage`: drainage of a packing that the DEM deforms under these loads.

Forces in N, pressures and stresses in Pa (tension positive), lengths in m.
"""

from tetrapore.mechanics._rings import pendular_rings
from tetrapore.mechanics.coupled import CoupledDrainageResult, coupled_drainage
from tetrapore.mechanics.forces import (
    INTERFACES,
    KINDS,
    WALL_ORDER,
    CapillaryForces,
    capillary_loads,
)
from tetrapore.mechanics.path import CapillaryPath, capillary_forces, capillary_path

__all__ = [
    "INTERFACES",
    "KINDS",
    "WALL_ORDER",
    "CapillaryForces",
    "CapillaryPath",
    "CoupledDrainageResult",
    "capillary_forces",
    "capillary_loads",
    "capillary_path",
    "coupled_drainage",
    "pendular_rings",
]
