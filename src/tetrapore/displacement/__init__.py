"""Step 3 of the pipeline: quasi-static displacement of the fluids.

`phases` (the phase-state codes) and `boundary` (reservoirs and excluded
pores) are shared by every displacement; `drainage` (module `_drainage`)
drains from any initial state; `result` holds what a displacement returns.
"""

from tetrapore.displacement._cycle import Branch, CycleResult, cycle
from tetrapore.displacement._drainage import TIE_RTOL, drainage
from tetrapore.displacement._imbibition import imbibition
from tetrapore.displacement.boundary import BoundaryConditions
from tetrapore.displacement.imbibition_result import ImbibitionResult
from tetrapore.displacement.phases import PHASE_NAMES, Phase
from tetrapore.displacement.result import (
    EXCLUDED,
    INVADED,
    NW_RESERVOIR,
    STATE_NAMES,
    TRAPPED,
    W_RESERVOIR,
    WETTING,
    DrainageResult,
    TrappedClusters,
)

__all__ = [
    "EXCLUDED",
    "INVADED",
    "NW_RESERVOIR",
    "PHASE_NAMES",
    "STATE_NAMES",
    "TIE_RTOL",
    "TRAPPED",
    "WETTING",
    "W_RESERVOIR",
    "BoundaryConditions",
    "Branch",
    "CycleResult",
    "DrainageResult",
    "ImbibitionResult",
    "Phase",
    "TrappedClusters",
    "cycle",
    "drainage",
    "imbibition",
]
