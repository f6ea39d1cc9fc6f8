"""Throat conductances of the pore-scale finite-volume model (Chareyre et al. 2012).

Each throat gets g = A_f R_h^2 / (2 mu L) (m^3 / (Pa s)): A_f the void area of
its cross-section (`PoreNetwork.throat_area`), R_h its hydraulic radius (the
void volume of the throat's share of its two pores over the solid surface
there, `_core.throat_shares`) and L the distance between its two pores' dual
(power-diagram) centres, or, as an option, their region centroids. See
docs/model.md, "Single-phase flow", for what each term approximates.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tetrapore import _core
from tetrapore._validation import check_threads, positive_number
from tetrapore.network.network import PoreNetwork

#: Throat lengths: between the pores' dual (power) centres, or their region centroids.
LENGTHS = ("dual", "centroid")
#: Throats per slice of the in-place arithmetic: its temporaries stay small and reused.
_CHUNK = 1 << 16
#: Walls in the solid surface of R_h: no-slip (counted) or free-slip (not counted).
WALL_CONDITIONS = ("no-slip", "free-slip")


@dataclass(frozen=True, eq=False)
class Conductances:
    """Hydraulic conductances of the throats of a network and the terms they are made of.

    Attributes
    ----------
    conductance : (T,) float64
        g = A_f R_h^2 / (2 mu L) (m^3 / (Pa s)); 0 for a throat of no void area.
    fluid_area : (T,) float64
        A_f, void area of the cross-section (m^2).
    hydraulic_radius : (T,) float64
        R_h = void volume / solid surface of the throat's share of its pores (m).
    length : (T,) float64
        L (m).
    void_volume, solid_surface : (T,) float64
        The two terms of R_h (m^3, m^2); the wall part of the surface is 0 for
        free-slip walls.
    mu : float
        Dynamic viscosity (Pa s).
    length_rule, walls : str
        The options that made them (`LENGTHS`, `WALL_CONDITIONS`).
    """

    conductance: np.ndarray
    fluid_area: np.ndarray
    hydraulic_radius: np.ndarray
    length: np.ndarray
    void_volume: np.ndarray
    solid_surface: np.ndarray
    mu: float
    length_rule: str
    walls: str


def check_network(network) -> PoreNetwork:
    """The network itself; TypeError for anything else."""
    if not isinstance(network, PoreNetwork):
        raise TypeError(
            f"needs a tetrapore.PoreNetwork, got {type(network).__name__}: build one with "
            "PoreNetwork.from_packing(packing)"
        )
    return network


def _distances(network, position: np.ndarray, threads: int) -> np.ndarray:
    """(T,) distances (m) between each throat's two ends (`PoreNetwork.throat_ends`),
    the squares added in axis order as np.linalg.norm does (`_core.throat_lengths`:
    at 1e6 spheres NumPy's passes over the 12e6 throats took 0.9 s of CPU)."""
    shift = network.throat_shift if any(network.periodic) else np.zeros((0, 3), np.int8)
    box = np.asarray(network.box, dtype=np.float64)
    return _core.throat_lengths(
        np.ascontiguousarray(position, dtype=np.float64),
        np.ascontiguousarray(network.throat_pores),
        np.ascontiguousarray(shift),
        np.ascontiguousarray(box[1] - box[0]),
        threads,
    )


def _choice(value, name: str, allowed: tuple) -> str:
    if value not in allowed:
        raise ValueError(f"{name}={value!r} is not known: use one of {', '.join(allowed)}")
    return value


def throat_lengths(network, rule: str = "dual", *, threads: int = 0) -> np.ndarray:
    """(T,) throat lengths L (m): distances between the two pores' centres of `rule`.

    Parameters
    ----------
    network : PoreNetwork
        The network (m).
    rule : {"dual", "centroid"}
        "dual": the pores' power-diagram centres (those of a pore with walls
        lie on its wall planes, the limit of the far wall spheres); "centroid":
        the centroids of the pores' regions.
    threads : int
        Worker threads (0: all cores); the result does not depend on it.

    Raises
    ------
    ValueError
        When two pores of a throat have the same dual centre (co-spherical
        spheres, as in a lattice) or a pore has none: then L is 0 or undefined
        and the model does not apply; use ``length="centroid"``.
    """
    check_network(network)
    rule = _choice(rule, "length", LENGTHS)
    if rule == "centroid":
        centres = network.pore_centroid
    else:
        centres = _core.dual_centres(
            network.vertex_centres,
            np.ascontiguousarray(network.vertex_radii),
            np.ascontiguousarray(network.vertex_box),
            network.pore_vertices,
            check_threads(threads),
        )
    a, b = network.throat_pores[:, 0], network.throat_pores[:, 1]
    length = _distances(network, centres, check_threads(threads))
    # A length this small against the grains is a coincidence of dual centres, not a throat.
    tiny = 1e-9 * 2.0 * float(np.min(network.packing.radii))
    bad = np.nonzero(~(length > tiny))[0]
    if len(bad):
        t = int(bad[0])
        raise ValueError(
            f"{len(bad)} throat(s) join pores whose {rule} centres coincide or do not exist "
            f"(first: throat {t}, pores {a[t]} and {b[t]}, L = {length[t]:.3g} m), as for "
            "co-spherical spheres in a lattice: the pore-scale finite-volume length is 0 there; "
            "use length='centroid'"
        )
    return length


def throat_conductances(
    network,
    mu: float = 1e-3,
    *,
    length: str = "dual",
    walls: str = "no-slip",
    threads: int = 0,
) -> Conductances:
    """Hydraulic conductances g = A_f R_h^2 / (2 mu L) of every throat.

    Parameters
    ----------
    network : PoreNetwork
        The network (m).
    mu : float
        Dynamic viscosity of the fluid (Pa s); 1e-3 is water at 20 C.
    length : {"dual", "centroid"}
        Throat length rule, see `throat_lengths`.
    walls : {"no-slip", "free-slip"}
        Whether the box walls count in the solid surface of R_h.
    threads : int
        Worker threads (0: all cores); the result does not depend on it.

    Returns
    -------
    Conductances
        g in m^3 / (Pa s) and its terms.

    Notes
    -----
    O(T) time and memory. No conductance is clamped: g follows the geometry
    in every unit system (YADE's FlowEngine clamps it by default, SPEC 7).
    """
    check_network(network)
    mu = positive_number(mu, "mu (Pa s)")
    walls = _choice(walls, "walls", WALL_CONDITIONS)
    threads = check_threads(threads)
    # The kernel reads each throat's second pore at its centroid: on a periodic
    # network, at its copy's that meets the first pore.
    pores, centroid, walls_of = network.second_pores_apart(
        network.pore_centroid, network.pore_walls
    )
    void, sphere_surface, wall_surface = _core.throat_shares(
        network.vertex_centres,
        np.ascontiguousarray(network.vertex_radii),
        np.ascontiguousarray(network.vertex_box),
        np.ascontiguousarray(centroid),
        np.ascontiguousarray(walls_of),
        np.ascontiguousarray(pores),
        network.throat_vertices,
        threads,
    )
    # In place, in buffers already paged in (12e6 throats at 1e6 spheres, where
    # each new array costs more than the arithmetic): the wall surface's holds
    # R_h once added in, and g is area * R_h**2 / (2 mu L) in that order.
    surface = sphere_surface
    if walls == "no-slip":
        surface += wall_surface
    # Divided everywhere, then 0 where there is no solid surface (a throat of no void
    # area): half the time of a masked divide.
    with np.errstate(divide="ignore", invalid="ignore"):
        r_h = np.divide(void, surface, out=wall_surface)
    r_h[~(surface > 0)] = 0.0
    lengths = throat_lengths(network, length, threads=threads)
    area = np.asarray(network.throat_area)
    g = np.square(r_h)
    g *= area
    for begin in range(0, len(g), _CHUNK):
        end = begin + _CHUNK
        g[begin:end] /= 2.0 * mu * lengths[begin:end]
    return Conductances(
        conductance=g,
        fluid_area=area,
        hydraulic_radius=r_h,
        length=lengths,
        void_volume=void,
        solid_surface=surface,
        mu=mu,
        length_rule=length,
        walls=walls,
    )
