"""tetrapore: pore-scale quasi-static two-phase flow in dense sphere packings.

The pipeline, one subpackage a step:

- `tetrapore.packing`: sphere packings (validated, read, written, lattices, DEM);
- `tetrapore.network`: the pore network of the regular triangulation, exact
  pore volumes and MS-P entry pressures;
- `tetrapore.displacement`: quasi-static primary drainage with trapping;
- `tetrapore.results`: figures and ParaView files;
- `tetrapore.ensembles`: the whole pipeline over many packings (local or Dask);
- `tetrapore.flow`: single-phase flow, throat conductances, permeability and
  the relative permeabilities of the two phases;
- `tetrapore.mechanics`: capillary forces and stress on the grains, Bishop's chi, a_nw,
  and the drainage coupled with the DEM.

All quantities are SI: metres, pascals, N/m; angles in radians inside the
code (the fronts that take angles say which unit they accept).
"""

from tetrapore.case import Case, CaseError
from tetrapore.displacement import (
    BoundaryConditions,
    CycleResult,
    DrainageResult,
    ImbibitionResult,
    Phase,
    TrappedClusters,
    cycle,
    drainage,
    imbibition,
)
from tetrapore.ensembles import EnsembleResult, SizeStudyResult, ensemble, size_study
from tetrapore.flow import (
    PermeabilityResult,
    RelativePermeabilityResult,
    permeability,
    relative_permeability,
    throat_conductances,
)
from tetrapore.mechanics import (
    CapillaryForces,
    CapillaryPath,
    CoupledDrainageResult,
    capillary_forces,
    capillary_loads,
    capillary_path,
    coupled_drainage,
)
from tetrapore.network import PoreNetwork, entry_radius
from tetrapore.packing import (
    GrainSizeDistribution,
    Packing,
    PackingError,
    PackingWarning,
    UnreachablePorosityError,
    culligan2004,
    fcc_packing,
    generate_packing,
    read_packing,
    simple_cubic_packing,
)

__version__ = "0.1.0"

__all__ = [
    "BoundaryConditions",
    "CapillaryForces",
    "CapillaryPath",
    "Case",
    "CaseError",
    "CoupledDrainageResult",
    "CycleResult",
    "DrainageResult",
    "EnsembleResult",
    "GrainSizeDistribution",
    "ImbibitionResult",
    "Packing",
    "PackingError",
    "PackingWarning",
    "PermeabilityResult",
    "Phase",
    "PoreNetwork",
    "RelativePermeabilityResult",
    "SizeStudyResult",
    "TrappedClusters",
    "UnreachablePorosityError",
    "__version__",
    "capillary_forces",
    "capillary_loads",
    "capillary_path",
    "coupled_drainage",
    "culligan2004",
    "cycle",
    "drainage",
    "ensemble",
    "entry_radius",
    "fcc_packing",
    "generate_packing",
    "imbibition",
    "permeability",
    "read_packing",
    "relative_permeability",
    "simple_cubic_packing",
    "size_study",
    "throat_conductances",
]
