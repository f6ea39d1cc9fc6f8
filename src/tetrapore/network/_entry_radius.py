"""Mayer-Stowe-Princen (MS-P) entry radius of one throat cross-section (SPEC 4.3).

A throat's cross-section is a facet of the regular triangulation cut by its
solids: three great circles of spheres (the triangle of the centres), two
circles and a wall line (the trapezoid between the two centres and their feet
on the wall), or one circle between two walls (the rectangle of the centre, its
feet on the walls and the walls' corner). At entry, the non-wetting (NW) phase
fills the middle of the section and the wetting phase the three corners, behind
circular-arc menisci of one radius ``r`` meeting the solids at the contact angle
``theta`` (measured through the wetting phase). The MS-P balance of forces on
the NW domain,

    (sigma / r) A_n(r) = sigma (L_nw(r) + L_ns(r) cos(theta)),

with ``A_n`` its area, ``L_nw`` the length of its menisci and ``L_ns`` of its
solid boundary (all exact, by Green's theorem over arcs and segments), fixes
the entry radius ``r_c`` and the entry capillary pressure ``Pe = sigma / r_c``.

Rule for gaps too wide to bridge (keeps ``Pe`` continuous as a gap opens):
the root of ``F(r) = A_n/r - L_nw - L_ns cos(theta)`` (decreasing) is sought
between ``r_min``, the smallest radius at which every pair of neighbouring
solids is bridged by a meniscus (0 when all touch or overlap; computed per
pair from its two radii and centre distance only, so every facet around one
pair gets the same bits), and the upper bound, ``min(r_inscribed, r_valid)``
with ``r_valid`` the largest radius at which the NW boundary is a simple curve
(for ``theta = 0``, ``r_inscribed``). ``r_inscribed`` is the radius of the
largest empty circle: the largest circle inside the section polygon that
overlaps no solid.

- ``status 0``: the root lies in the bracket.
- ``status 1``: ``F(r_min) < 0``; ``r_c = r_min``: the balance would need a
  radius too small to bridge the widest gap, so the NW phase enters as soon as
  it can pass that gap.
- ``status 2``: ``F(upper) > 0``; ``r_c = upper``: the NW phase enters as soon
  as a simple NW domain exists; ``r_c`` never exceeds ``r_inscribed``.
- ``status 3``: no radius is both bridged and valid (``r_min`` above the upper
  bound: wide gaps, at any ``theta`` including 0): ``r_c = min(r_min,
  r_inscribed)``; no NW domain exists there, so ``area_nw``, ``length_nw``
  and ``length_ns`` are NaN.
- ``status 4``: the circles overlap so much that the section has no void: it
  is closed, ``r_c = 0`` and ``Pe`` is infinite (never entered).
- ``status 5``: the void is in several parts (a solid reaches across the
  section to the opposite edge): each part is entered when its largest empty
  circle passes and the non-wetting phase needs one passage, so the easiest
  part governs, ``r_c = r_inscribed``; ``void_area`` is the sum of the parts,
  ``area_nw``, ``length_nw`` and ``length_ns`` are NaN.

Every section of valid solids gets these values: no valid input raises.

A corner between overlapping solids whose meniscus would turn inside out (for
example ``theta`` > 45 degrees in a right-angled wall corner) holds no wetting
phase: the NW boundary runs into the solids' corner point there.

The work is done by the C++ kernel ``tetrapore._core.entry_radii`` (about a
microsecond per section, any number of threads with identical results).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tetrapore import _core
from tetrapore._validation import as_float_array, contact_angle, positive_number

__all__ = ["STATUS", "ThroatEntry", "entry_radius"]

#: Meaning of ``ThroatEntry.status``.
STATUS = {
    0: "root of the MS-P balance inside [r_min, upper bound]",
    1: "clamped to r_min: entered as soon as the NW phase can pass the widest gap",
    2: "clamped to the upper bound (inscribed radius or last simple NW domain)",
    3: "no bridged and valid radius: r_entry = min(r_min, r_inscribed)",
    4: "closed: no void in the section, r_entry = 0 and the entry pressure is infinite",
    5: "void in several parts: the easiest part governs, r_entry = r_inscribed",
}


@dataclass(frozen=True)
class ThroatEntry:
    """MS-P entry state of one throat cross-section. Lengths in m, areas in m^2.

    Attributes
    ----------
    r_entry : float
        Entry radius ``r_c`` (m): the meniscus radius at entry.
    r_inscribed : float
        Radius of the largest empty circle of the section (m): the largest
        circle inside the section polygon overlapping no solid; the upper bound.
    r_min : float
        Smallest radius at which every pair of neighbouring solids is bridged
        by a meniscus (m): the lower bound (0 when all touch or overlap).
    void_area : float
        Area of the section polygon not covered by solid (m^2), overlaps once.
    area_nw : float
        Area ``A_n`` of the non-wetting domain at ``r_entry`` (m^2).
    length_nw : float
        Length ``L_nw`` of the menisci at ``r_entry`` (m).
    length_ns : float
        Length ``L_ns`` of the NW domain's solid boundary at ``r_entry`` (m).
        ``area_nw``, ``length_nw`` and ``length_ns`` are NaN for status 3 and 5.
    status : int
        How ``r_entry`` was found, see `STATUS` (0 = balance solved).
    """

    r_entry: float
    r_inscribed: float
    r_min: float
    void_area: float
    area_nw: float
    length_nw: float
    length_ns: float
    status: int

    def entry_pressure(self, sigma: float) -> float:
        """Entry capillary pressure ``Pe = sigma / r_entry`` (Pa).

        Parameters
        ----------
        sigma : float
            Interfacial tension between the phases (N/m), > 0.

        Returns
        -------
        float
            Entry pressure (Pa); ``inf`` for a closed section (status 4).
        """
        sigma = positive_number(sigma, "sigma")
        return sigma / self.r_entry if self.r_entry > 0 else math.inf


def entry_radius(centres, radii, *, walls=(), theta=0.0, degrees=False) -> ThroatEntry:
    """MS-P entry radius of one throat cross-section.

    Parameters
    ----------
    centres : (k, 2) array_like of float
        Circle centres in the section plane (m); ``k`` = 1, 2 or 3.
    radii : (k,) array_like of float
        Circle radii (m), > 0.
    walls : sequence of (point, normal), optional
        ``3 - k`` wall lines, each a point on the line (2,) (m) and its unit
        normal (2,) pointing into the void.
    theta : float, optional
        Contact angle through the wetting phase, in [0, pi/2) radians (or
        [0, 90) degrees with ``degrees=True``).
    degrees : bool, optional
        Read ``theta`` in degrees.

    Returns
    -------
    ThroatEntry
        Entry radius, bounds, void area and the NW domain at entry.

    Raises
    ------
    ValueError
        For shapes that do not match, ``k + len(walls) != 3``, non-finite
        values, a radius <= 0, a circle centre inside another circle or behind
        a wall, a normal not of unit length, ``theta`` out of range, or a
        degenerate (collinear) section.

    Notes
    -----
    The solids are taken in the order circles then walls, and put in
    counter-clockwise order automatically. See the module docstring for the
    physics and the rule for gaps too wide to bridge. For ``theta = 0`` the NW
    domain is the morphological opening of the void by a disc of radius ``r``,
    and ``r_entry`` solves ``r = area / perimeter`` of that opening.

    References
    ----------
    Mayer, R. P., Stowe, R. A. (1965). J. Colloid Sci. 20, 893-911,
    doi:10.1016/0095-8522(65)90061-9. Princen, H. M. (1969). J. Colloid
    Interface Sci. 30, 69-75, doi:10.1016/0021-9797(69)90379-8.

    Examples
    --------
    Three equal touching grains of radius 1 mm, perfectly wetting:

    >>> import numpy as np
    >>> from tetrapore.network._entry_radius import entry_radius
    >>> R = 1e-3
    >>> c = R * np.array([[0.0, 0.0], [2.0, 0.0], [1.0, np.sqrt(3.0)]])
    >>> t = entry_radius(c, [R, R, R])
    >>> round(t.r_entry / R, 6), round(t.r_inscribed / R, 6), t.status
    (0.088341, 0.154701, 0)
    >>> round(t.entry_pressure(0.0728))  # Pa, water-air
    824
    """
    centres = as_float_array(centres, "centres", ndim=2, width=2)
    radii = as_float_array(radii, "radii", ndim=1)
    if radii.shape[0] != centres.shape[0]:
        raise ValueError(
            f"radii has {radii.shape[0]} values for {centres.shape[0]} centres; "
            "give one radius per centre"
        )
    walls = list(walls)
    if centres.shape[0] + len(walls) != 3:
        raise ValueError(
            f"a throat section has three solids; got {centres.shape[0]} circles and "
            f"{len(walls)} walls (give 3 circles, 2 circles and 1 wall, or 1 circle and 2 walls)"
        )
    if centres.shape[0] == 0:
        raise ValueError("a throat section needs at least one circle; three walls were given")
    solids = np.zeros((1, 3, 6))
    k = centres.shape[0]
    solids[0, :k, 1:3] = centres
    solids[0, :k, 3] = radii
    for w, wall in enumerate(walls):
        try:
            point, normal = wall
        except (TypeError, ValueError):
            raise ValueError(f"walls[{w}] must be a pair (point, normal), got {wall!r}") from None
        point = as_float_array(point, f"walls[{w}] point", ndim=1)
        normal = as_float_array(normal, f"walls[{w}] normal", ndim=1)
        if point.shape != (2,) or normal.shape != (2,):
            raise ValueError(
                f"walls[{w}] point and normal must each have 2 coordinates, "
                f"got shapes {point.shape} and {normal.shape}"
            )
        solids[0, k + w] = [1.0, point[0], point[1], 0.0, normal[0], normal[1]]
    theta = contact_angle(theta, degrees=degrees)
    out = _core.entry_radii(solids, np.array([theta]), 1, True)
    return ThroatEntry(
        **{name: float(out[name][0]) for name in _FLOAT_FIELDS}, status=int(out["status"][0])
    )


_FLOAT_FIELDS = (
    "r_entry",
    "r_inscribed",
    "r_min",
    "void_area",
    "area_nw",
    "length_nw",
    "length_ns",
)
