"""Step 3 of the pipeline: quasi-static displacement of the fluids (primary drainage)."""

from tetrapore.displacement.boundary import BoundaryConditions
from tetrapore.displacement.drainage import TIE_RTOL, drainage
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
    "STATE_NAMES",
    "TIE_RTOL",
    "TRAPPED",
    "WETTING",
    "W_RESERVOIR",
    "BoundaryConditions",
    "DrainageResult",
    "TrappedClusters",
    "drainage",
]
