"""Single-phase flow on the network: conductances and permeability (after the network step).

- `throat_conductances`: g = A_f R_h^2 / (2 mu L) of the pore-scale
  finite-volume model (Chareyre et al. 2012, Transp. Porous Media 92:473);
- `permeability`: steady Stokes flow between two opposite walls, k in m^2
  and darcy, pore pressures and throat fluxes; `kozeny_carman`, the reference;
- `phase_conductances`: the throat conductances of each phase in a
  displacement state, with the wetting films in the corners of drained throats;
- `relative_permeability`: kr_w and kr_nw along a drainage, an imbibition or
  every branch of a cycle.
"""

from tetrapore.flow._linear import SOLVERS, SolverInfo, pressure_system, solve_spd
from tetrapore.flow._permeability import DARCY, PermeabilityResult, kozeny_carman, permeability
from tetrapore.flow._relperm import RelativePermeabilityResult, relative_permeability
from tetrapore.flow.conductance import (
    LENGTHS,
    WALL_CONDITIONS,
    Conductances,
    throat_conductances,
    throat_lengths,
)
from tetrapore.flow.phase_conductance import FilmGeometry, PhaseConductances, phase_conductances

__all__ = [
    "DARCY",
    "LENGTHS",
    "SOLVERS",
    "WALL_CONDITIONS",
    "Conductances",
    "FilmGeometry",
    "PermeabilityResult",
    "PhaseConductances",
    "RelativePermeabilityResult",
    "SolverInfo",
    "kozeny_carman",
    "permeability",
    "phase_conductances",
    "pressure_system",
    "relative_permeability",
    "solve_spd",
    "throat_conductances",
    "throat_lengths",
]
