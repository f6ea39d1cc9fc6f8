"""Step 3 of the pipeline: quasi-static displacement of the fluids (primary drainage)."""

from tetrapore.displacement.drainage import drainage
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
    "TRAPPED",
    "WETTING",
    "W_RESERVOIR",
    "DrainageResult",
    "TrappedClusters",
    "drainage",
]
