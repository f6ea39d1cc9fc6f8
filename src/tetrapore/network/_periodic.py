"""The regular triangulation of a periodic packing, by ghost copies.

The spheres and their copies shifted by one period within a margin of the
faces of the periodic axes are triangulated together (walls only on the
other axes). Every cell then stands for a class of translates; the
canonical cell of a class is the translate whose anchor (its sphere vertex
of lowest sphere id) is the sphere itself, and each facet leads to the
canonical cell of the neighbour's class (`_core.periodic_cells`). With a
margin wide enough, the canonical cells are exactly the cells of the
periodic triangulation: they tile the box, and every one has all its
neighbours. The margin starts at three largest diameters and doubles
while some facet finds no canonical neighbour.

Degenerate packings (groups of spheres on one orthosphere, as in lattices)
are triangulated by CGAL's symbolic perturbation, whose choices follow the
order of the coordinates: a copy splits such a group as the original does
only if it is an exact translate. The triangulation therefore sees the
centres rounded to multiples of a power of two q (1e-13 of the box or finer)
and the periods rounded to multiples of q too, so that every shift by a
period is exact; the geometry then uses the true centres and periods.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tetrapore import _core
from tetrapore.packing.periodic import MAX_IMAGE, ghost_copies, grown_box


@dataclass(frozen=True)
class Ghosts:
    """The vertices of a periodic network: spheres and their shifted copies.

    Attributes
    ----------
    sphere : (V,) int64
        The sphere each vertex is a copy of (rows 0..N-1: the spheres themselves).
    image : (V, 3) int64
        The copy's shift in periods along x, y, z (at most MAX_IMAGE).
    margin : float
        How far beyond the periodic faces the copies reach (m).
    """

    sphere: np.ndarray
    image: np.ndarray
    margin: float

    def centres(self, packing) -> np.ndarray:
        """(V, 3) vertex centres (m)."""
        length = packing.box[1] - packing.box[0]
        return np.ascontiguousarray(packing.centres[self.sphere] + self.image * length)

    def box(self, packing) -> np.ndarray:
        """(2, 3) the box (m) of the triangulation of the vertices: grown along the
        periodic axes so that its walls there lie beyond every copy (and are in no pore)."""
        return _wall_box(packing.box, packing.periodic, self.margin)


def triangulate(packing, threads: int = 0):
    """Canonical cells of the periodic triangulation of `packing`.

    Parameters
    ----------
    packing : Packing
        The spheres and box (m), periodic along at least one axis.
    threads : int, optional
        Threads that number the cells (0: all cores); the result does not depend on it.

    Returns
    -------
    cells : (M, 4) int64
        Vertex ids (rows of the ghosts) and wall codes of each pore.
    neighbours : (M, 4) int64
        The pore across each facet.
    shift : (M, 4, 3) int8
        The period shift of the neighbour's copy across each facet.
    hidden : (N,) bool
        Spheres that are no pore's vertex.
    ghosts : Ghosts

    Raises
    ------
    RuntimeError
        When no margin up to `MAX_IMAGE` periods closes the triangulation
        (not met: it would be a bug).
    """
    periodic = packing.periodic
    period = float(np.min((packing.box[1] - packing.box[0])[np.array(periodic)]))
    margin = min(6.0 * float(packing.radii.max()), period)
    widest = MAX_IMAGE * period  # copies reach MAX_IMAGE periods out at most
    centres, box_q = _exact_frame(packing)
    while True:
        c, r, sphere, image = ghost_copies(centres, packing.radii, box_q, periodic, margin)
        cells, neighbours, _ = _core.regular_triangulation(
            c, r, _wall_box(box_q, periodic, margin), threads
        )
        keep, neighbours, shift, unmatched = _core.periodic_cells(
            cells, neighbours, sphere, image, periodic
        )
        if unmatched == 0:
            break
        if margin >= widest:
            raise RuntimeError(
                f"the periodic triangulation does not close: {unmatched} facets find no "
                f"matching pore across the box faces with copies {MAX_IMAGE} periods out; "
                "this is a bug of tetrapore: please report it with the packing file"
            )
        margin = min(2.0 * margin, widest)
    cells = cells[keep]
    used = np.zeros(packing.n, dtype=bool)
    used[sphere[cells[cells >= 0]]] = True
    return cells, neighbours, shift, ~used, Ghosts(sphere, image, margin)


def _wall_box(box, periodic, margin: float) -> np.ndarray:
    """`box` grown by 1.5 `margin` (m) along the periodic axes: the copies reach
    `margin` beyond the faces with their centres, and no sphere is larger than a
    sixth of the margin (it starts at three largest diameters)."""
    return np.ascontiguousarray(grown_box(box, periodic, 1.5 * margin))


def _exact_frame(packing):
    """The centres and box on a grid of a power of two q, fine enough (at most 2^-44 of
    the largest coordinate, below 1e-13) that they move by round-off only, and coarse
    enough that a shift by a period (a multiple of q) is exact."""
    extent = float(np.max(np.abs(packing.box)))
    q = 2.0 ** (np.ceil(np.log2(extent)) - 44)
    centres = np.round(packing.centres / q) * q
    box = np.round(packing.box / q) * q
    return centres, box


def throat_shift(neighbours: np.ndarray, shift: np.ndarray) -> np.ndarray:
    """(T, 3) int8: the shift of each throat's second pore's copy, in the throat order
    of `_core.network_topology` (by lower pore, then facet)."""
    lower = neighbours > np.arange(len(neighbours))[:, None]
    return np.ascontiguousarray(shift[lower])
