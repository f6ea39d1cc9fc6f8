"""The `Packing`: N spheres (centre, radius) in an axis-aligned box, validated.

A packing is valid (SPEC 2) when every number is finite, every radius > 0,
every centre lies inside the box, no sphere crosses a wall by more than
`wall_tolerance` of its radius, and no centre lies inside another sphere
(|ci - cj| > max(ri, rj)); contacts and moderate overlaps are allowed.
Along a periodic axis the box has no walls: spheres cross its faces freely,
pairs meet across them (nearest image), and the side must be at least four
largest diameters.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from tetrapore import _core
from tetrapore._validation import _list, as_float_array, positive_number
from tetrapore.packing.periodic import axis_names, ghost_copies, periodic_axes

#: Default largest crossing of a wall, as a fraction of the sphere's radius.
WALL_TOLERANCE = 0.05


class PackingError(ValueError):
    """A packing or packing file that cannot be used; the message says why and how to fix it.

    Attributes
    ----------
    spheres : (K,) int ndarray or None
        0-based indices of the spheres at fault, when the fault is theirs
        (so that a file reader can name their lines).
    """

    def __init__(self, message, spheres=None):
        super().__init__(message)
        self.spheres = None if spheres is None else np.asarray(spheres, dtype=np.int64)


class PackingWarning(UserWarning):
    """Something about a packing that was accepted but deserves a look."""


class Packing:
    """Spheres in an axis-aligned box. All lengths in metres.

    Parameters
    ----------
    centres : (N, 3) array_like of float
        Sphere centres (m).
    radii : (N,) array_like of float
        Sphere radii (m), all > 0.
    box : (2, 3) array_like of float
        ``[[xmin, ymin, zmin], [xmax, ymax, zmax]]`` (m); z is vertical, the
        top wall is ``z = zmax``.
    metadata : dict, optional
        Provenance (generator, parameters, seed...), saved with the file.
    wall_tolerance : float, optional
        Largest allowed crossing of a wall, as a fraction of the radius, in
        [0, 1] (a centre must stay in the box); kept as an attribute.
    periodic : bool, str or three bools, optional
        Axes along which the box is periodic (no walls; the side is the
        period): True for all, axis names such as ``"xy"``, or one flag per
        axis. Default: none (six walls).

    Raises
    ------
    PackingError
        For any input that violates SPEC 2, naming the offending spheres.

    Examples
    --------
    >>> import tetrapore as tp
    >>> p = tp.Packing([[0.5e-3, 0.5e-3, 0.5e-3]], [0.5e-3], [[0, 0, 0], [1e-3, 1e-3, 1e-3]])
    >>> p.n
    1
    """

    def __init__(
        self, centres, radii, box, *, metadata=None, wall_tolerance=WALL_TOLERANCE, periodic=False
    ):
        if np.size(radii) == 0 and np.size(centres) == 0:
            raise PackingError("a packing needs at least one sphere; the input has none")
        try:
            centres = as_float_array(centres, "centres", ndim=2, width=3)
            radii = as_float_array(radii, "radii", ndim=1)
            box = as_float_array(box, "box", ndim=2, width=3)
        except (TypeError, ValueError) as exc:
            raise PackingError(str(exc)) from None
        wall_tolerance = _wall_tolerance(wall_tolerance)
        try:
            periodic = periodic_axes(periodic)
        except ValueError as exc:
            raise PackingError(str(exc)) from None
        self._periodic = periodic
        self._pairs = None
        _check(centres, radii, box, wall_tolerance, periodic)
        centres.setflags(write=False)
        radii.setflags(write=False)
        box.setflags(write=False)
        self._centres, self._radii, self._box = centres, radii, box
        self.metadata = dict(metadata or {})
        self._wall_tolerance = wall_tolerance

    # -- data ---------------------------------------------------------------
    @property
    def centres(self) -> np.ndarray:
        """(N, 3) float64, read-only: sphere centres (m)."""
        return self._centres

    @property
    def radii(self) -> np.ndarray:
        """(N,) float64, read-only: sphere radii (m)."""
        return self._radii

    @property
    def box(self) -> np.ndarray:
        """(2, 3) float64, read-only: ``[lo, hi]`` corners of the box (m)."""
        return self._box

    @property
    def wall_tolerance(self) -> float:
        """Largest crossing of a wall this packing was checked against (fraction of the radius)."""
        return self._wall_tolerance

    @property
    def periodic(self) -> tuple[bool, bool, bool]:
        """Whether the box is periodic along x, y and z (no walls there)."""
        return self._periodic

    @property
    def n(self) -> int:
        """Number of spheres."""
        return len(self._radii)

    @property
    def box_volume(self) -> float:
        """Volume of the box (m^3)."""
        return float(np.prod(self._box[1] - self._box[0]))

    @property
    def overlapping_pairs(self) -> np.ndarray:
        """(P, 2) int64: pairs i < j of spheres that overlap (|ci - cj| < ri + rj).

        Pairs that touch to within 1e-9 of the smallest radius (round-off in
        lattices) count as contacts, not overlaps. Along periodic axes the
        nearest images are paired.
        """
        return self._overlaps()[0]

    def _overlaps(self):
        """The overlapping pairs and their centre distances (m), computed once."""
        if self._pairs is None:
            slack = -1e-9 * float(self._radii.min())
            self._pairs = _pairs(self._centres, self._radii, self._box, self._periodic, slack)
        return self._pairs

    @property
    def solid_volume(self) -> float:
        """Volume of solid inside the box (m^3), overlaps counted once.

        Sphere volumes minus the caps beyond the walls minus the lenses of
        overlapping pairs. Exact unless three spheres share a common point
        (then the triple part is subtracted twice; harmless for the moderate
        overlaps of DEM packings).
        """
        r = self._radii
        total = (4.0 / 3.0) * np.pi * np.sum(r**3)
        lo, hi = self._box
        walled = ~np.array(self._periodic)
        for depth in (self._centres - lo, hi - self._centres):
            cut = np.clip(r[:, None] - depth[:, walled], 0.0, None)  # caps beyond each wall
            total -= np.sum(np.pi * cut**2 * (3.0 * r[:, None] - cut) / 3.0)
        p, d = self._overlaps()
        if len(p):
            total -= np.sum(lens_volume(r[p[:, 0]], r[p[:, 1]], d))
        return float(total)

    @property
    def porosity(self) -> float:
        """Void fraction of the box (dimensionless)."""
        return 1.0 - self.solid_volume / self.box_volume

    # -- files --------------------------------------------------------------
    def save(self, path) -> Path:
        """Write the packing in tetrapore's text format (SPEC 2); returns the path.

        Comment lines start with ``#``; ``# box xmin ymin zmin xmax ymax zmax``;
        ``# wall_tolerance t`` when it is not the default; ``# meta {json}``
        holds the metadata; then one sphere a line, ``x y z r`` in metres,
        with 17 significant digits so that a reload is exact.
        """
        path = Path(path)
        lo, hi = self._box
        lines = ["# tetrapore packing, lengths in metres"]
        lines.append("# box " + " ".join(f"{v:.17g}" for v in (*lo, *hi)))
        if self._wall_tolerance != WALL_TOLERANCE:
            lines.append(f"# wall_tolerance {self._wall_tolerance:.17g}")
        if any(self._periodic):
            lines.append(f"# periodic {axis_names(self._periodic)}")
        if self.metadata:
            lines.append("# meta " + json.dumps(self.metadata, sort_keys=True))
        lines.append("# x y z r")
        data = np.column_stack([self._centres, self._radii])
        lines.extend(" ".join(f"{v:.17g}" for v in row) for row in data)
        from tetrapore._files import atomic_path

        with atomic_path(path) as tmp:
            tmp.write_text("\n".join(lines) + "\n")
        return path

    # -- display ------------------------------------------------------------
    def summary(self) -> str:
        """A few lines: sphere count, size range, box, porosity."""
        ext = self._box[1] - self._box[0]
        d = 2 * self._radii
        wrap = f", periodic along {axis_names(self._periodic)}" if any(self._periodic) else ""
        return (
            f"Packing: {self.n} spheres, diameters {d.min():.4g} to {d.max():.4g} m{wrap}\n"
            f"  box {ext[0]:.4g} x {ext[1]:.4g} x {ext[2]:.4g} m, porosity {self.porosity:.4f}, "
            f"{len(self.overlapping_pairs)} overlapping pairs"
        )

    def __repr__(self) -> str:
        ext = self._box[1] - self._box[0]
        return f"<Packing n={self.n} box={ext[0]:.3g}x{ext[1]:.3g}x{ext[2]:.3g} m>"


def lens_volume(r1, r2, d):
    """Volume (m^3) common to two spheres of radii r1, r2 (m) at centre distance d (m).

    Zero when they do not overlap; valid for |r1 - r2| < d (no sphere inside the other).
    """
    r1, r2, d = np.broadcast_arrays(
        np.asarray(r1, float), np.asarray(r2, float), np.asarray(d, float)
    )
    h = np.clip(r1 + r2 - d, 0.0, None)
    with np.errstate(invalid="ignore", divide="ignore"):
        v = np.pi * h**2 * (d**2 + 2 * d * (r1 + r2) - 3 * (r1 - r2) ** 2) / (12 * d)
    return np.where(h > 0, v, 0.0)


def _wall_tolerance(value) -> float:
    try:
        value = positive_number(value, "wall_tolerance", allow_zero=True)
    except (TypeError, ValueError) as exc:
        raise PackingError(str(exc)) from None
    if value > 1:
        raise PackingError(
            f"wall_tolerance must be at most 1 (a fraction of the radius; a centre on the wall "
            f"crosses it by one radius), got {value:g}"
        )
    return value


def _check(centres, radii, box, wall_tolerance, periodic) -> None:
    n = len(radii)
    if n == 0:
        raise PackingError("a packing needs at least one sphere; the input has none")
    if len(centres) != n:
        raise PackingError(f"{len(centres)} centres but {n} radii: give one radius per centre")
    lo, hi = box
    if box.shape != (2, 3) or np.any(hi <= lo):
        raise PackingError(
            "box must be [[xmin, ymin, zmin], [xmax, ymax, zmax]] with min < max, "
            f"got {box.tolist()}"
        )
    bad = np.nonzero(radii <= 0)[0]
    if len(bad):
        raise PackingError(
            f"radii must be > 0 (metres); spheres {_list(bad)} have radius "
            f"{_list_values(radii[bad])}",
            spheres=bad,
        )
    outside = np.nonzero(np.any((centres < lo) | (centres > hi), axis=1))[0]
    if len(outside):
        raise PackingError(
            f"spheres {_list(outside)} have their centres outside the box {box.tolist()}; "
            "enlarge the box or remove them",
            spheres=outside,
        )
    walled = ~np.array(periodic)
    short = np.flatnonzero(~walled & (hi - lo < 8.0 * radii.max()))
    if len(short):
        names = ", ".join("xyz"[a] for a in short)
        raise PackingError(
            f"the periodic box side along {names} is shorter than four largest diameters "
            f"({8.0 * radii.max():.4g} m): enlarge the box or give that axis walls"
        )
    depth = np.minimum(centres - lo, hi - centres)[:, walled].min(axis=1, initial=np.inf)
    crossing = np.nonzero(radii - depth > wall_tolerance * radii)[0]
    if len(crossing):
        worst = crossing[np.argmax((radii - depth)[crossing] / radii[crossing])]
        raise PackingError(
            f"spheres {_list(crossing)} cross a wall by more than {wall_tolerance:g} of their "
            f"radius (sphere {worst}: {radii[worst] - depth[worst]:.3g} m of radius "
            f"{radii[worst]:.3g} m); move them inside or enlarge the box",
            spheres=crossing,
        )
    pairs, d = _pairs(centres, radii, box, periodic, 0.0)
    if len(pairs):
        inside = d <= np.maximum(radii[pairs[:, 0]], radii[pairs[:, 1]])
        if inside.any():
            bad = pairs[inside]
            shown = ", ".join(f"({i}, {j})" for i, j in bad[:5])
            more = f" and {len(bad) - 5} more" if len(bad) > 5 else ""
            raise PackingError(
                f"the centre of a sphere lies inside another for pairs {shown}{more}; "
                "the regular triangulation needs |ci - cj| > max(ri, rj): separate or merge them",
                spheres=np.unique(bad),
            )


def _pairs(centres, radii, box, periodic, slack):
    """Pairs i < j closer than ri + rj + slack (m), nearest images along periodic
    axes, and their centre distances (m). O(N log N)."""
    if not any(periodic):
        p = _core.overlapping_pairs(centres, radii, slack)
        return p, np.linalg.norm(centres[p[:, 0]] - centres[p[:, 1]], axis=1)
    n = len(radii)
    c, r, sphere, _ = ghost_copies(centres, radii, box, periodic, 2.0 * float(radii.max()))
    p = _core.overlapping_pairs(c, r, slack)
    p = p[p.min(axis=1) < n]  # pairs of two copies repeat pairs with a sphere
    d = np.linalg.norm(c[p[:, 0]] - c[p[:, 1]], axis=1)
    ij = np.sort(sphere[p], axis=1)
    ij, first = np.unique(ij, axis=0, return_index=True)
    return ij.astype(np.int64), d[first]


def _list_values(values, limit: int = 4) -> str:
    text = ", ".join(f"{v:.3g}" for v in values[:limit])
    return text + (", ..." if len(values) > limit else "")
