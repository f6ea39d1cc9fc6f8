"""Pendular rings at the sphere pairs inside drained regions."""

from __future__ import annotations

import numpy as np

from tetrapore import _core


def drained_edges(
    network, non_wetting: np.ndarray, pressure: np.ndarray, pw: float, sigma: float, threads: int
):
    """Sphere pairs (edges of the triangulation) all of whose pores hold the non-wetting phase,
    near enough to hold a pendular ring at their capillary pressure.

    Parameters
    ----------
    network : PoreNetwork
        The pores and their vertices.
    non_wetting : (M,) bool
        Pores that hold the non-wetting phase.
    pressure : (M,) float64
        Pressure of each pore's fluid (Pa).
    pw : float
        Pressure of the rings' liquid (Pa).
    sigma : float
        Interfacial tension (N/m).
    threads : int
        Worker threads (0: all cores); the result does not depend on it.

    Returns
    -------
    pairs : (K, 2) int64
        The edges as vertex ids (i < j, ascending; on a periodic network one
        vertex pair for each pair of spheres at a given shift, in key order).
    pn : (K,) float64
        Lowest non-wetting pressure around each edge (Pa).
    edge_of, pore_of : (E,) int64
        Every (edge, pore) incidence of those edges: the edge's row in
        `pairs` and the pore.

    Notes
    -----
    A ring needs Pc = pn - pw > 0 and spans a gap below 2 sigma / Pc
    (`ring_loads`): every edge with a ring has a gap below 2 sigma over the
    least Pc of the drained pores, and only those edges are listed (with a
    margin of 1e-6 of it for round-off), so that the pairs too far apart at
    every pressure cost no grouping. On a periodic network every near edge is
    grouped, drained or not, and the copies joined by a sort: O(M log M).
    """
    m = network.n_pores
    pc = pressure[non_wetting] - pw
    pc = pc[pc > 0]
    if not len(pc):
        empty = np.zeros(0, dtype=np.int64)
        return np.zeros((0, 2), dtype=np.int64), np.zeros(0), empty, empty
    periodic = any(network.periodic)
    # On a periodic network one sphere pair can be the edge of pores that hold it
    # at different copies: every near edge is listed, and the copies of a pair are
    # joined before asking whether all its pores are drained.
    drained = np.ones(m, np.uint8) if periodic else non_wetting.astype(np.uint8)
    pairs, pore, start = _core.drained_edges(
        network.pore_vertices,
        network.vertex_centres,
        np.ascontiguousarray(network.vertex_radii),
        drained,
        2.0 * sigma / float(pc.min()) * (1 + 1e-6),
        threads,
    )
    edge_of = np.repeat(np.arange(len(pairs), dtype=np.int64), np.diff(start))
    if periodic and len(pairs):
        pairs, edge_of, pore = _joined_copies(network, pairs, edge_of, pore)
        wet = np.bincount(edge_of, weights=~non_wetting[pore], minlength=len(pairs)) > 0
        keep = np.flatnonzero(~wet)
        row = np.full(len(pairs), -1, dtype=np.int64)
        row[keep] = np.arange(len(keep))
        mine = row[edge_of] >= 0
        pairs, edge_of, pore = pairs[keep], row[edge_of[mine]], pore[mine]
    if not len(pairs):
        return pairs, np.zeros(0), pore, pore
    # The incidences run edge by edge.
    first = np.flatnonzero(np.r_[True, edge_of[1:] != edge_of[:-1]])
    low = np.minimum.reduceat(pressure[pore], first)
    return pairs, low, edge_of, pore


def _joined_copies(network, pairs, edge_of, pore):
    """The edges of a periodic network's vertex pairs joined by the sphere pair and the
    shift between them (one edge a pair of spheres at a given relative image): each
    edge as its first vertex pair, and the (edge, pore) incidences, each once."""
    from tetrapore.packing.periodic import MAX_IMAGE

    sphere, image = network.vertex_sphere, network.vertex_image
    a, b = sphere[pairs[:, 0]], sphere[pairs[:, 1]]
    rel = image[pairs[:, 1]] - image[pairs[:, 0]]
    span = 4 * MAX_IMAGE + 1
    code = ((rel[:, 0] + 2 * MAX_IMAGE) * span + rel[:, 1] + 2 * MAX_IMAGE) * span + (
        rel[:, 2] + 2 * MAX_IMAGE
    )
    # The pair read from its lower sphere (from the lower code for a sphere and its copy).
    flip = (a > b) | ((a == b) & (code > span**3 // 2))
    lo, hi = np.where(flip, b, a), np.where(flip, a, b)
    code = np.where(flip, span**3 - 1 - code, code)
    key = (lo * network.packing.n + hi) * span**3 + code
    _, first, edge = np.unique(key, return_index=True, return_inverse=True)
    incidence = np.unique(np.column_stack([edge[edge_of], pore]), axis=0)
    return pairs[first], incidence[:, 0], incidence[:, 1]


def ring_loads(centres, radii, pairs, pc, theta, sigma, threads):
    """The toroidal rings of `pairs` at capillary pressures `pc` (Pa, one a pair).

    Returns the kernel's dict (`_core.pendular_rings`) plus ``axis`` (K, 3),
    the unit vector from the first sphere to the second, and ``distance``
    (K,) (m). A meridian of curvature 1/r1 > Pc / sigma spans a gap of at
    most 2 r1, so pairs farther apart than 2 sigma / Pc have no ring and are
    not passed to the kernel.
    """
    d = centres[pairs[:, 1]] - centres[pairs[:, 0]]
    dist = np.linalg.norm(d, axis=1)
    ri, rj = radii[pairs[:, 0]], radii[pairs[:, 1]]
    kappa = np.asarray(pc, dtype=np.float64) / sigma
    near = np.flatnonzero((kappa > 0) & (dist - ri - rj < 2.0 / np.maximum(kappa, 1e-300)))
    rings = _core.pendular_rings(
        ri[near], rj[near], dist[near], kappa[near], float(theta), float(sigma), threads
    )
    out = {
        "force": np.zeros(len(pairs)),
        "neck": np.zeros(len(pairs)),
        "area": np.zeros(len(pairs)),
    }
    for name in out:
        out[name][near] = rings[name]
    out["axis"] = d / dist[:, None] if len(dist) else np.zeros((0, 3))
    out["distance"] = dist
    return out


def pendular_rings(r1, r2, distance, pc, *, sigma: float, theta: float = 0.0) -> dict:
    """Toroidal pendular rings between pairs of spheres at capillary pressures `pc`.

    Parameters
    ----------
    r1, r2, distance : (K,) array_like
        The spheres' radii and the distance of their centres (m); each
        distance above both radii (no centre inside the other sphere).
    pc : (K,) array_like or float
        Capillary pressure Pn - Pw of each ring (Pa).
    sigma : float
        Interfacial tension (N/m).
    theta : float
        Contact angle through the liquid on both spheres (radians, [0, pi/2)).

    Returns
    -------
    dict of (K,) float64 ndarray
        ``force``: attraction along the axis by the gorge method, 2 pi sigma
        neck + pi neck^2 Pc (N), 0 where no ring exists at that Pc (ruptured
        or not formed); ``neck`` (m); ``area`` of the interface (m^2);
        ``filling_1``, ``filling_2``: half filling angles on each sphere
        (rad, NaN without a ring).

    Notes
    -----
    The ring is the stable root (on the falling branch of the curvature
    against the filling angle) of 1/r - 1/neck = Pc / sigma for the toroidal
    meridian; see docs/model.md. As the ring vanishes between touching
    spheres the force tends to 2 pi R sigma cos(theta), R = 2 r1 r2 / (r1 + r2).
    """
    from tetrapore._validation import contact_angle, positive_number

    sigma = positive_number(sigma, "sigma (N/m)")
    theta = contact_angle(theta)
    arrays = np.broadcast_arrays(*(np.asarray(a, dtype=np.float64) for a in (r1, r2, distance, pc)))
    r1, r2, distance, pc = (np.ascontiguousarray(a.ravel()) for a in arrays)
    out = _core.pendular_rings(r1, r2, distance, pc / sigma, theta, sigma, 0)
    return {
        "force": out["force"],
        "neck": out["neck"],
        "area": out["area"],
        "filling_1": out["filling_i"],
        "filling_2": out["filling_j"],
    }
