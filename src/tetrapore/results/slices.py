"""Exact plane sections of a packing: sphere discs and pore-region polygons.

A plane normal to one axis cuts each sphere of centre distance d < R from
it in a disc of radius sqrt(R^2 - d^2), and each pore region (SPEC 4.2: a
tetrahedron of sphere centres, or for a wall pore the prism, hexahedron or
box between the centres and the walls, as in ``cpp/network/pore_geometry.h``)
in a convex polygon. Every region is convex and the regions tile the box, so
the polygons of the pores cut by the plane tile the box's section.

A region that only touches the plane (a vertex, an edge or a face in it) is
assigned to the plane when it lies on the high side: a region belongs to the
section when ``min(d) <= 0 < max(d)`` over its vertices' signed distances d.
This half-open rule counts a face lying in the plane exactly once, so the
polygon areas sum to the section's area even when the plane passes through
sphere centres (as in a lattice).

All lengths in metres.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

_AXES = {0: 0, 1: 1, 2: 2, "x": 0, "y": 1, "z": 2}

#: Kinds of pore region by number of wall vertices (0 to 3).
REGION_KINDS = ("tetrahedron", "prism", "hexahedron", "box")


def check_axis(axis) -> int:
    """Axis index 0, 1, 2 of 0/1/2 or 'x'/'y'/'z'; a clear error otherwise."""
    key = axis.lower() if isinstance(axis, str) else axis
    if isinstance(key, bool) or key not in _AXES:
        raise ValueError(f"axis must be 0, 1, 2 or 'x', 'y', 'z', got {axis!r}")
    return _AXES[key]


def plane_axes(axis: int) -> tuple[int, int]:
    """The two in-plane axes (horizontal, vertical) of a section normal to `axis`.

    The flow axis z is kept vertical for the vertical sections x and y.
    """
    return {0: (1, 2), 1: (0, 2), 2: (0, 1)}[axis]


def check_position(box: np.ndarray, axis: int, position) -> float:
    """The plane's coordinate (m): the box's middle by default, else inside the box."""
    lo, hi = float(box[0][axis]), float(box[1][axis])
    if position is None:
        return 0.5 * (lo + hi)
    if isinstance(position, bool):
        raise TypeError(f"position must be a number in m, got {position!r}")
    try:
        p = float(position)
    except (TypeError, ValueError):
        raise TypeError(f"position must be a number in m, got {position!r}") from None
    if not lo <= p <= hi:
        raise ValueError(
            f"position {p!r} m is outside the box along {'xyz'[axis]}: [{lo!r}, {hi!r}] m; "
            "give a plane that cuts the box (default: its middle)"
        )
    return p


def region_vertices(network) -> tuple[np.ndarray, np.ndarray]:
    """Vertices of every pore's region, as in ``cpp/network/pore_geometry.cpp``.

    Parameters
    ----------
    network : PoreNetwork

    Returns
    -------
    vertices : (M, 8, 3) float64 ndarray
        Region vertices (m). Tetrahedron: the 4 centres (rows 4..7 repeat
        row 0). Prism (one wall): centres a, b, c, then their feet a', b',
        c' on the wall (rows 6, 7 repeat row 0). Hexahedron (two walls):
        a, b, a1, b1 (feet on the first wall), a2, b2 (on the second), a12,
        b12 (on the edge). Box (three walls): a, a1, a2, a3, a12, a13, a23,
        a123. Walls are taken in the order they appear in `pore_vertices`.
    n_walls : (M,) int64 ndarray
        Number of wall vertices of each pore (0..3): index into `REGION_KINDS`.
    """
    cells = np.asarray(network.pore_vertices, dtype=np.int64)
    centres = np.asarray(network.vertex_centres, dtype=np.float64)  # with periodic copies
    box = np.asarray(network.box, dtype=np.float64)
    m = cells.shape[0]
    is_wall = cells < 0
    n_walls = is_wall.sum(axis=1)
    if (n_walls > 3).any():
        raise ValueError("a pore has four wall vertices: not a network of a packing")
    # Stable sort puts the real vertices first and the walls after, each in
    # cell order, as pore_region does.
    order = np.argsort(is_wall, axis=1, kind="stable")
    v = np.take_along_axis(cells, order, axis=1)
    out = np.empty((m, 8, 3))

    def onto(p, code):
        # Foot of points p (k, 3) on walls code (k,): one coordinate set to the wall's.
        q = p.copy()
        a = (-code - 1) // 2
        side = (-code - 1) % 2
        q[np.arange(len(q)), a] = box[side, a]
        return q

    for k in range(4):
        sel = np.flatnonzero(n_walls == k)
        if not len(sel):
            continue
        vv = v[sel]
        real = centres[vv[:, : 4 - k]]  # (s, 4 - k, 3)
        w = vv[:, 4 - k :]
        if k == 0:
            pts = [real[:, i] for i in range(4)] + [real[:, 0]] * 4
        elif k == 1:
            feet = [onto(real[:, i], w[:, 0]) for i in range(3)]
            pts = [real[:, 0], real[:, 1], real[:, 2], *feet, real[:, 0], real[:, 0]]
        elif k == 2:
            a, b = real[:, 0], real[:, 1]
            a1, b1 = onto(a, w[:, 0]), onto(b, w[:, 0])
            a2, b2 = onto(a, w[:, 1]), onto(b, w[:, 1])
            pts = [a, b, a1, b1, a2, b2, onto(a1, w[:, 1]), onto(b1, w[:, 1])]
        else:
            a = real[:, 0]
            a1, a2, a3 = onto(a, w[:, 0]), onto(a, w[:, 1]), onto(a, w[:, 2])
            a12 = onto(a1, w[:, 1])
            pts = [a, a1, a2, a3, a12, onto(a1, w[:, 2]), onto(a2, w[:, 2]), onto(a12, w[:, 2])]
        out[sel] = np.stack(pts, axis=1)
    return out, n_walls.astype(np.int64)


def _hull_2d(p: np.ndarray) -> np.ndarray:
    """Convex hull (counter-clockwise, no repeated or collinear points) of (k, 2) points."""
    p = np.unique(p, axis=0)  # sorted by x then y: the monotone chain's order
    if len(p) < 3:
        return p

    def chain(points):
        h = []
        for q in points:
            while len(h) >= 2:
                o, a = h[-2], h[-1]
                if (a[0] - o[0]) * (q[1] - o[1]) - (a[1] - o[1]) * (q[0] - o[0]) <= 0:
                    h.pop()
                else:
                    break
            h.append(q)
        return h

    lower, upper = chain(p), chain(p[::-1])
    return np.array(lower[:-1] + upper[:-1])


def polygon_area(poly: np.ndarray) -> float:
    """Area of a simple polygon (k, 2) by the shoelace formula (m^2); 0 for k < 3."""
    if len(poly) < 3:
        return 0.0
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


def convex_section(vertices: np.ndarray, axis: int, position: float) -> np.ndarray:
    """Section of the convex hull of `vertices` (k, 3) by the plane x[axis] = position.

    Returns the polygon's (q, 2) in-plane coordinates (the axes of
    `plane_axes`), counter-clockwise; fewer than 3 rows when the section
    has no area.
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    d = vertices[:, axis] - position
    k = len(vertices)
    i, j = np.triu_indices(k, 1)
    cross = ((d[i] < 0) & (d[j] > 0)) | ((d[i] > 0) & (d[j] < 0))
    i, j = i[cross], j[cross]
    t = (d[i] / (d[i] - d[j]))[:, None]
    pts = np.vstack([vertices[i] + t * (vertices[j] - vertices[i]), vertices[d == 0]])
    h, v = plane_axes(axis)
    return _hull_2d(pts[:, [h, v]])


@dataclass(frozen=True)
class Section:
    """The exact section of a packing and its pore network by one plane.

    Attributes
    ----------
    axis : int
        Normal of the plane (0 x, 1 y, 2 z).
    position : float
        The plane's coordinate along `axis` (m).
    axes : (int, int)
        The in-plane axes (horizontal, vertical) of the 2-D coordinates.
    extent : (4,) float64 ndarray
        The box's section (h0, h1, v0, v1) in m.
    pores : (P,) int64 ndarray
        Pores whose region meets the plane with an area > 0, ascending.
    polygons : list of (q, 2) float64 ndarrays
        Each pore's section, counter-clockwise, in m.
    areas : (P,) float64 ndarray
        Area of each polygon (m^2).
    spheres : (S,) int64 ndarray
        Spheres cut by the plane (|d| < R), ascending.
    disc_centres : (S, 2) float64 ndarray
        Centres of their discs, in m.
    disc_radii : (S,) float64 ndarray
        Radii sqrt(R^2 - d^2) of the discs (m).
    """

    axis: int
    position: float
    axes: tuple
    extent: np.ndarray
    pores: np.ndarray
    polygons: list
    areas: np.ndarray
    spheres: np.ndarray
    disc_centres: np.ndarray
    disc_radii: np.ndarray

    @property
    def box_area(self) -> float:
        """Area of the box's section (m^2)."""
        h0, h1, v0, v1 = self.extent
        return float((h1 - h0) * (v1 - v0))


def sphere_discs(centres, radii, axis, position):
    """Discs cut from spheres by the plane x[axis] = position (m).

    Returns (indices, (S, 2) disc centres, (S,) disc radii sqrt(R^2 - d^2)),
    for the spheres with |d| < R (a tangent sphere leaves no area).
    """
    axis = check_axis(axis)
    c = np.asarray(centres, dtype=np.float64)
    r = np.asarray(radii, dtype=np.float64)
    d = c[:, axis] - float(position)
    idx = np.flatnonzero(np.abs(d) < r)
    h, v = plane_axes(axis)
    rad = np.sqrt(np.maximum(r[idx] ** 2 - d[idx] ** 2, 0.0))
    return idx, np.ascontiguousarray(c[idx][:, [h, v]]), rad


def section(network, axis="y", position=None) -> Section:
    """Exact section of a network's packing and pore regions by an axis-normal plane.

    Parameters
    ----------
    network : PoreNetwork
    axis : {"x", "y", "z", 0, 1, 2}
        Normal of the plane (default y: a vertical x-z section).
    position : float, optional
        Coordinate of the plane along `axis` in m (default the box's middle).

    Returns
    -------
    Section

    Notes
    -----
    O(M) to find the cut pores, then O(1) per cut pore (at most 8 vertices).
    """
    axis = check_axis(axis)
    box = np.asarray(network.box, dtype=np.float64)
    position = check_position(box, axis, position)
    verts, _ = region_vertices(network)
    d = verts[:, :, axis] - position
    cut = np.flatnonzero((d.min(axis=1) <= 0) & (d.max(axis=1) > 0))
    pores, polygons, areas = [], [], []
    for p in cut:
        poly = convex_section(verts[p], axis, position)
        a = polygon_area(poly)
        if a > 0:
            pores.append(p)
            polygons.append(poly)
            areas.append(a)
    idx, dc, dr = sphere_discs(network.packing.centres, network.packing.radii, axis, position)
    h, v = plane_axes(axis)
    extent = np.array([box[0, h], box[1, h], box[0, v], box[1, v]])
    return Section(
        axis=axis,
        position=position,
        axes=(h, v),
        extent=extent,
        pores=np.asarray(pores, dtype=np.int64),
        polygons=polygons,
        areas=np.asarray(areas, dtype=np.float64),
        spheres=idx,
        disc_centres=dc,
        disc_radii=dr,
    )
