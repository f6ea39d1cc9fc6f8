"""Step 1 of the pipeline: sphere packings (validated containers, files, lattices, DEM)."""

from tetrapore.packing.generate import UnreachablePorosityError, generate_packing
from tetrapore.packing.grain_size import GrainSizeDistribution, culligan2004
from tetrapore.packing.io import read_packing
from tetrapore.packing.lattice import fcc_packing, simple_cubic_packing
from tetrapore.packing.packing import Packing, PackingError, PackingWarning

__all__ = [
    "GrainSizeDistribution",
    "Packing",
    "PackingError",
    "PackingWarning",
    "UnreachablePorosityError",
    "culligan2004",
    "fcc_packing",
    "generate_packing",
    "read_packing",
    "simple_cubic_packing",
]
