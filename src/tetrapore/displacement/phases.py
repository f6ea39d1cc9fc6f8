"""The phase state of a pore, shared by every displacement and every writer.

A leaf module: it imports nothing of tetrapore, so that the displacements,
their results and the writers (figures, ParaView) can all depend on it.
States are stored as int8 arrays of these codes; the codes are part of the
file formats and never change meaning.
"""

from __future__ import annotations

from enum import IntEnum


class Phase(IntEnum):
    """Phase state of a pore (int8 code)."""

    #: wetting phase linked to the wetting reservoir
    WETTING = 0
    #: non-wetting phase linked to the non-wetting reservoir
    NON_WETTING = 1
    #: wetting phase cut off from the wetting reservoir: keeps its volume
    TRAPPED_WETTING = 2
    #: pore of the non-wetting reservoir: fixed, not counted
    NW_RESERVOIR = 3
    #: pore of the wetting reservoir: fixed, not counted
    W_RESERVOIR = 4
    #: takes no part (closed side walls): not counted
    EXCLUDED = 5
    #: non-wetting phase cut off from the non-wetting reservoir: keeps its volume
    TRAPPED_NON_WETTING = 6

    @property
    def label(self) -> str:
        """Lower-case name, as written in files (``phase_codes``)."""
        return self.name.lower()


#: Code -> name, for files and legends.
PHASE_NAMES = {int(p): p.label for p in Phase}

#: Codes whose pore holds the wetting phase.
WETTING_PHASES = (Phase.WETTING, Phase.TRAPPED_WETTING, Phase.W_RESERVOIR)
#: Codes whose pore holds the non-wetting phase.
NON_WETTING_PHASES = (Phase.NON_WETTING, Phase.TRAPPED_NON_WETTING, Phase.NW_RESERVOIR)
