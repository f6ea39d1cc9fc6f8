"""Conductances of the wetting and non-wetting phases in a displacement state.

Which throat carries which phase (docs/model.md, "Relative permeability"):

- a throat whose two pores hold the wetting phase carries it in bulk, with
  the single-phase conductance;
- a throat with a non-wetting pore at either end carries the wetting phase
  only along the corners of its cross-section: the films left behind arcs of
  radius sigma / Pc between each pair of solids (`_core.corner_films`), each
  corner a channel of hydraulic radius area / wetted solid;
- a throat carries the non-wetting phase when its two pores hold it, the
  non-wetting phase has entered it (entry pressure at or below the highest Pc
  of the path), it is not snapped off, and neither pore is cut off from the
  non-wetting reservoir (a trapped cluster is held in place by capillarity;
  no film links it to the rest); it then fills the middle of the section,
  the void area less the corners;
- trapped wetting clusters conduct like the rest: the corner films join them
  to the wetting phase around them (the film assumption of the imbibition);
- excluded pores (closed sides) carry nothing; reservoir pores on the two
  walls of the flow hold both phases (they stand for the fluids beyond the
  walls), elsewhere their own; a throat between two such pores carries the
  wetting phase (no throat carries both phases in bulk).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tetrapore import _core
from tetrapore._validation import check_threads, contact_angle, positive_number
from tetrapore.displacement.phases import NON_WETTING_PHASES, WETTING_PHASES, Phase
from tetrapore.flow.conductance import Conductances, check_network, throat_conductances
from tetrapore.network.snap_off import snap_off_radius

_RESERVOIRS = (Phase.NW_RESERVOIR, Phase.W_RESERVOIR)


@dataclass(frozen=True, eq=False)
class PhaseConductances:
    """Throat conductances of the two phases in one state, for unit viscosity.

    Divide by a phase's viscosity (Pa s) for m^3 / (Pa s).

    Attributes
    ----------
    wetting, non_wetting : (T,) float64
        Conductance times viscosity (m^3) of each throat for each phase.
    corner : (T,) bool
        Throats where the wetting phase flows only in the corner films.
    film_area : (T,) float64
        Wetting area of the corner films (m^2) where `corner` or the
        non-wetting phase flows; 0 elsewhere.
    capped : int
        Corner throats whose film conductance was lowered to the throat's
        conductance less the non-wetting one, so that the two phases together
        never conduct more than the throat does in single-phase flow.
    """

    wetting: np.ndarray
    non_wetting: np.ndarray
    corner: np.ndarray
    film_area: np.ndarray
    capped: int


class FilmGeometry:
    """What the phase conductances of one network need at any state.

    Computed once (single-phase conductances, entry and snap-off radii), so
    that the states along a curve cost only their corner films.

    Parameters
    ----------
    network : PoreNetwork
        The network (m).
    sigma : float
        Interfacial tension (N/m).
    theta : float
        Contact angle through the wetting phase (radians, [0, pi/2)).
    conductances : Conductances, optional
        Single-phase conductances of this network (`throat_conductances`);
        computed with its defaults otherwise.
    threads : int
        Worker threads (0: all cores); the result does not depend on it.
    """

    def __init__(self, network, sigma: float, theta: float, conductances=None, threads: int = 0):
        check_network(network)
        self.network = network
        self.sigma = positive_number(sigma, "sigma (N/m)")
        self.theta = contact_angle(theta)
        self.threads = check_threads(threads)
        if conductances is None:
            conductances = throat_conductances(network, threads=self.threads)
        elif (
            not isinstance(conductances, Conductances)
            or len(conductances.conductance) != network.n_throats
        ):
            raise ValueError(
                "conductances must be the Conductances of this network "
                "(tetrapore.throat_conductances(network))"
            )
        self.conductances = conductances
        # Viscosity-free: g mu = A_f R_h^2 / (2 L), m^3.
        self.bulk = conductances.conductance * conductances.mu
        self.void_area = np.asarray(network.throat_area)
        r_entry = np.asarray(network.entry_radius(self.theta))
        with np.errstate(divide="ignore"):
            self.entry_pressure = np.where(r_entry > 0, self.sigma / r_entry, np.inf)
        # The corners are valid up to the radius where the menisci meet
        # (snap-off); a throat that never snaps off keeps them at entry.
        self.r_cap = np.maximum(r_entry, snap_off_radius(network, self.theta, threads=self.threads))

    def films(self, throats: np.ndarray, pc: float):
        """(area m^2, factor m^4) of the corner films of `throats` at capillary pressure pc (Pa).

        The meniscus radius is sigma / pc, at most each throat's `r_cap`.
        """
        r = self.r_cap[throats]
        if pc > 0:
            r = np.minimum(r, self.sigma / pc)
        net = self.network
        area, factor = _core.corner_films(
            net.vertex_centres,
            np.ascontiguousarray(net.vertex_radii),
            np.ascontiguousarray(net.vertex_box),
            np.ascontiguousarray(self.network.throat_vertices[throats]),
            self.theta,
            np.ascontiguousarray(r),
            self.threads,
        )
        return np.minimum(area, self.void_area[throats]), factor


def phase_conductances(
    geometry: FilmGeometry,
    state,
    pc: float,
    *,
    cut=None,
    pc_max: float = 0.0,
    fixed=None,
) -> PhaseConductances:
    """Conductances of both phases (times their viscosity) in one displacement state.

    Parameters
    ----------
    geometry : FilmGeometry
        The network's geometry at the displacement's sigma and theta.
    state : (M,) array_like of int
        `tetrapore.Phase` code of every pore (``result.state_at(pc)``).
    pc : float
        Capillary pressure of the state (Pa), >= 0: the films' meniscus radius is sigma / pc.
    cut : (T,) array_like of bool, optional
        Throats snapped off (``result.cut_at(pc)``): no non-wetting phase in them.
    pc_max : float
        Highest capillary pressure (Pa) of the path before this state: the
        non-wetting phase has entered the throats whose entry pressure is at
        most max(pc, pc_max).
    fixed : (M,) array_like of bool, optional
        Pores at a fixed pressure of the flow (its two walls): reservoir pores
        there hold both phases.

    Returns
    -------
    PhaseConductances
    """
    net = geometry.network
    m, t = net.n_pores, net.n_throats
    state = np.asarray(state)
    if state.shape != (m,) or not np.isin(state, [int(p) for p in Phase]).all():
        raise ValueError(
            f"state must be ({m},) Phase codes (result.state_at(pc)), got shape {state.shape}"
        )
    pc = positive_number(pc, "pc (Pa)", allow_zero=True)
    cut = np.zeros(t, bool) if cut is None else np.asarray(cut, dtype=bool)
    fixed = np.zeros(m, bool) if fixed is None else np.asarray(fixed, dtype=bool)
    if cut.shape != (t,) or fixed.shape != (m,):
        raise ValueError(f"cut must be ({t},) and fixed ({m},) booleans")
    both = np.isin(state, _RESERVOIRS) & fixed
    wet = np.isin(state, WETTING_PHASES) | both
    # A non-wetting cluster cut off from its reservoir stays in place.
    nw_moves = (np.isin(state, NON_WETTING_PHASES) & (state != Phase.TRAPPED_NON_WETTING)) | both
    part = state != Phase.EXCLUDED
    a, b = net.throat_pores[:, 0], net.throat_pores[:, 1]
    g = geometry.bulk
    live = part[a] & part[b] & (g > 0)
    bulk_w = live & wet[a] & wet[b]
    corner = live & ~bulk_w
    # Between two pores holding both phases (reservoirs at the flow walls) the
    # wetting phase alone: the phases share no throat in bulk.
    bulk_nw = (
        corner
        & nw_moves[a]
        & nw_moves[b]
        & (geometry.entry_pressure <= max(pc, float(pc_max)))
        & ~cut
    )
    need = np.flatnonzero(corner | bulk_nw)
    film_area = np.zeros(t)
    factor = np.zeros(t)
    film_area[need], factor[need] = geometry.films(need, pc)
    g_nw = np.zeros(t)
    nw = np.flatnonzero(bulk_nw)
    g_nw[nw] = g[nw] * ((geometry.void_area[nw] - film_area[nw]) / geometry.void_area[nw]) ** 2
    g_w = np.where(bulk_w, g, 0.0)
    c = np.flatnonzero(corner)
    film = factor[c] / (2.0 * geometry.conductances.length[c])
    room = g[c] - g_nw[c]
    g_w[c] = np.minimum(film, room)
    return PhaseConductances(
        wetting=g_w,
        non_wetting=g_nw,
        corner=corner,
        film_area=film_area,
        capped=int(np.count_nonzero(film > room)),
    )
