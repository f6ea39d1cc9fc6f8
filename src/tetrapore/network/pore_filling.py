"""Imbibition thresholds of the pore bodies: when a drained pore refills.

Three criteria, all for a pore whose wetting phase (films, pendular rings,
the menisci of its throats) is in place as Pc falls:

``"rings"`` (default; Haines and Melrose, worked out for sphere packings by
    Gladkikh and Bryant 2005): the pendular rings left at the contacts of
    the pore's solids (sphere-sphere and sphere-wall) grow as Pc falls; when
    two of them meet on a solid they share (a sphere, or the wall of two
    sphere-wall rings), the interface in the pore is no longer stable and
    the pore fills. Toroidal rings at the curvature Pc / sigma = 1/r1 -
    1/r_neck, contact angle theta on every solid. A pore with no two rings
    on one solid (too few contacts) falls back to ``"inscribed"``.
``"inscribed"``: the pore fills when Pc drops to 2 sigma cos(theta) / R,
    R the radius of the sphere inscribed in the pore body (tangent to its
    four solids).
``"yade"``: sigma / R, as YADE's two-phase engine (its pore-body radius, the
    same tangent sphere, without the factor 2 and cos theta).

R is the tangent sphere whose centre lies in the pore's region; where there
is none (flat cells), R is the largest inscribed radius of the pore's
throats (the body is at least as wide as its widest window).

Closed forms (regular tetrahedral pore of four touching equal spheres,
theta = 0): R = (sqrt(6)/2 - 1) r = 0.22474 r, so "inscribed" gives
Pc r / sigma = 8.899; the rings meet at a filling angle of 30 degrees, at
Pc r / sigma = 1/r1 - 1/r2 = 4.098 (r1 = 0.15470 r, r2 = 0.42265 r). A sphere
in a box edge (touching two walls): its two wall rings meet at filling angles of
45 degrees, r1 = (3 - 2 sqrt 2) r, neck (4 sqrt 2 - 5) r, Pc r / sigma = 4.306.
"""

from __future__ import annotations

import numpy as np

from tetrapore._validation import check_threads, contact_angle, positive_number
from tetrapore.network._derived import packing_kernel

CRITERIA = ("rings", "inscribed", "yade")


def pore_body_radius(network, *, threads: int = 0) -> np.ndarray:
    """(M,) radius in m of the sphere inscribed in each pore body (see the module)."""
    r_body, _ = _kernel(network, 0.0, False, threads)
    return _with_fallback(network, r_body)


def filling_pressure(
    network,
    sigma: float = 0.0728,
    theta: float = 0.0,
    criterion: str = "rings",
    *,
    threads: int = 0,
) -> np.ndarray:
    """(M,) capillary pressure in Pa at which each pore fills as Pc falls.

    Parameters
    ----------
    network : PoreNetwork
    sigma : float
        Interfacial tension, N/m.
    theta : float
        Contact angle through the wetting phase, radians, in [0, pi/2).
    criterion : {"rings", "inscribed", "yade"}
        See the module docstring.
    threads : int
        Worker threads (0: all cores); the result does not depend on it.
    """
    sigma = positive_number(sigma, "sigma (N/m)")
    theta = contact_angle(theta)
    if criterion not in CRITERIA:
        raise ValueError(
            f"criterion must be one of {', '.join(map(repr, CRITERIA))}, got {criterion!r}"
        )
    r_body, kappa = _kernel(network, theta, criterion == "rings", threads)
    r_body = _with_fallback(network, r_body)
    # A pore with no width at all (every throat closed) never fills: -inf.
    width = np.where(r_body > 0, r_body, 1.0)
    if criterion == "yade":
        return np.where(r_body > 0, sigma / width, -np.inf)
    inscribed = np.where(r_body > 0, 2.0 * sigma * np.cos(theta) / width, -np.inf)
    if criterion == "inscribed":
        return inscribed
    return np.where(np.isfinite(kappa), sigma * kappa, inscribed)


def _kernel(network, theta, rings, threads):
    return packing_kernel(
        network, "pore_filling", network.pore_vertices, theta, rings, threads=check_threads(threads)
    )


def _with_fallback(network, r_body):
    """Where no tangent sphere lies in the region: the widest window's radius."""
    missing = ~(r_body > 0)
    if missing.any():
        widest = np.zeros(network.n_pores)
        r_in = np.asarray(network.throat_inscribed_radius, dtype=np.float64)
        for side in (0, 1):
            np.maximum.at(widest, network.throat_pores[:, side], r_in)
        r_body = np.where(missing, widest, r_body)
    return r_body
