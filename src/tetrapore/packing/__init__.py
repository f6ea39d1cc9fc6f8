"""Step 1 of the pipeline: sphere packings (validated containers, files, lattices)."""

from tetrapore.packing.io import read_packing
from tetrapore.packing.lattice import fcc_packing, simple_cubic_packing
from tetrapore.packing.packing import Packing, PackingError, PackingWarning

__all__ = [
    "Packing",
    "PackingError",
    "PackingWarning",
    "fcc_packing",
    "read_packing",
    "simple_cubic_packing",
]
