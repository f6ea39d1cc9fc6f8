"""Snap-off of the non-wetting thread in a throat, as Pc falls (imbibition).

The throat's cross-section is the one of the MS-P entry pressure
(`tetrapore.network._entry_radius`, `tetrapore.entry_radius`). Below the entry pressure the wetting
phase in the section's corners grows behind arcs of radius r = sigma / Pc;
the non-wetting thread snaps off at the smallest r at which two neighbouring
corner menisci meet: their arcs touch, or their contact points coincide on
the solid between them. Three equal touching circles, theta = 0: r =
(5 - 2 sqrt 6) R = 0.10102 R, Pc R / sigma = 9.899 (the thread enters at
11.320). A section that is entered at its upper bound (MS-P status 2) holds
no thread below its entry pressure and snaps off there; one with no simple
bridged thread (status 3, 4, 5) or whose corners stay dry never snaps off
(-inf).
"""

from __future__ import annotations

import numpy as np

from tetrapore import _core
from tetrapore._validation import check_threads, contact_angle, positive_number
from tetrapore.network._derived import derived


def snap_off_radius(network, theta: float = 0.0, *, threads: int = 0) -> np.ndarray:
    """(T,) snap-off radius of every throat in m (0 where it never snaps off).

    `theta`: contact angle through the wetting phase, radians in [0, pi/2).
    """
    theta = contact_angle(theta)
    threads = check_threads(threads)
    p = network.packing
    return derived(
        network,
        ("snap_off", theta),
        lambda: _core.snap_off_radii(
            p.centres,
            p.radii,
            np.ascontiguousarray(p.box),
            np.ascontiguousarray(network.throat_vertices),
            theta,
            threads,
        ),
    )


def snap_off_pressure(
    network, sigma: float = 0.0728, theta: float = 0.0, *, threads: int = 0
) -> np.ndarray:
    """(T,) capillary pressure in Pa at which each throat snaps off as Pc falls.

    sigma / r (sigma in N/m, r the snap-off radius), -inf where it never does.
    """
    sigma = positive_number(sigma, "sigma (N/m)")
    r = snap_off_radius(network, theta, threads=threads)
    return np.where(r > 0, sigma / np.where(r > 0, r, 1.0), -np.inf)
