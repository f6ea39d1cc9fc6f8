"""Snap-off of the non-wetting thread in a throat, as Pc falls (imbibition).

Two models of when the wetting phase in a throat's corners closes it:

``"rings"`` (default)
    The corners of a throat between touching grains hold the pendular rings
    at those contacts. As Pc falls they swell, and the thread snaps off when
    two of them meet on a grain of the throat: the toroidal rings of
    `tetrapore.network.pore_filling`, with both their curvatures (the
    meridian arc and the neck, Pc = sigma (1/r1 - 1/r2)). Three equal
    touching spheres, theta = 0: the rings meet at a filling angle of 30
    degrees, Pc R / sigma = 4.098, where the rings of the regular
    tetrahedral pore meet too. A pore's ring threshold is the largest of its
    faces', so with the ``"rings"`` filling criterion a throat never snaps
    off before both its pores fill: snap-off then acts only with the other
    filling criteria. A throat with a wall or fewer than two contacts on a
    grain never snaps off (-inf).
``"section"``
    The cross-section of the MS-P entry pressure (`tetrapore.entry_radius`)
    with corner arcs of radius r = sigma / Pc, as in drainage: the thread
    snaps off at the smallest r at which two neighbouring corner menisci
    meet (their arcs touch, or their contact points coincide on the solid
    between them). Three equal touching circles, theta = 0: r = (5 - 2 sqrt
    6) R = 0.10102 R, Pc R / sigma = 9.899 (the thread enters at 11.320). A
    section entered at its upper bound (MS-P status 2) holds no thread below
    its entry pressure and snaps off there; one with no simple bridged
    thread (status 3, 4, 5) or whose corners stay dry never snaps off
    (-inf). The in-plane arcs leave out the negative curvature of the rings'
    necks along the throat: at a given Pc they are wider than the rings
    (r1 = 0.078 R against 0.101 R at 9.9 in the equilateral throat), so this
    model snaps off earlier, at a higher Pc; in sphere packings it runs ahead
    of the pore filling and cuts off nearly every drained pore (docs/model.md).
"""

from __future__ import annotations

import numpy as np

from tetrapore._validation import check_threads, contact_angle, positive_number
from tetrapore.network._derived import packing_kernel


def snap_off_radius(network, theta: float = 0.0, *, threads: int = 0) -> np.ndarray:
    """(T,) snap-off radius of every throat in m (0 where it never snaps off).

    `theta`: contact angle through the wetting phase, radians in [0, pi/2).
    """
    theta = contact_angle(theta)
    return packing_kernel(
        network, "snap_off_radii", network.throat_vertices, theta, threads=check_threads(threads)
    )


#: Snap-off models (see the module docstring).
MODELS = ("rings", "section")


def snap_off_pressure(
    network,
    sigma: float = 0.0728,
    theta: float = 0.0,
    model: str = "rings",
    *,
    threads: int = 0,
) -> np.ndarray:
    """(T,) capillary pressure in Pa at which each throat snaps off as Pc falls.

    Parameters
    ----------
    network : PoreNetwork
    sigma : float
        Interfacial tension, N/m.
    theta : float
        Contact angle through the wetting phase, radians, in [0, pi/2).
    model : {"rings", "section"}
        See the module docstring.
    threads : int
        Worker threads (0: all cores); the result does not depend on it.

    Returns
    -------
    (T,) float64 ndarray
        Pa; -inf where the throat never snaps off.
    """
    sigma = positive_number(sigma, "sigma (N/m)")
    if model not in MODELS:
        raise ValueError(
            f"snap-off model must be one of {', '.join(map(repr, MODELS))}, got {model!r}"
        )
    if model == "section":
        r = snap_off_radius(network, theta, threads=threads)
        return np.where(r > 0, sigma / np.where(r > 0, r, 1.0), -np.inf)
    kappa = ring_meeting_curvature(network, theta, threads=threads)
    return np.where(np.isfinite(kappa), sigma * kappa, -np.inf)


def ring_meeting_curvature(network, theta: float = 0.0, *, threads: int = 0) -> np.ndarray:
    """(T,) curvature Pc / sigma in 1/m at which two pendular rings of each throat meet.

    NaN where they never do. `theta`: contact angle, radians in [0, pi/2).
    """
    theta = contact_angle(theta)
    return packing_kernel(
        network,
        "throat_ring_meeting",
        network.throat_vertices,
        theta,
        threads=check_threads(threads),
    )
