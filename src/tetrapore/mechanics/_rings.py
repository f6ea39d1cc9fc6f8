"""Pendular rings at the sphere pairs inside drained regions."""

from __future__ import annotations

import numpy as np

from tetrapore import _core

_PAIRS = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]


def drained_edges(cells: np.ndarray, non_wetting: np.ndarray, pressure: np.ndarray, n: int):
    """Sphere pairs (edges of the triangulation) all of whose pores hold the non-wetting phase.

    Parameters
    ----------
    cells : (M, 4) int64
        Pore vertices (sphere ids, wall codes < 0).
    non_wetting : (M,) bool
        Pores that hold the non-wetting phase.
    pressure : (M,) float64
        Pressure of each pore's fluid (Pa).
    n : int
        Number of spheres.

    Returns
    -------
    pairs : (K, 2) int64
        The edges (i < j), ascending.
    pn : (K,) float64
        Lowest non-wetting pressure around each edge (Pa).
    edge_of, pore_of : (E,) int64
        Every (edge, pore) incidence of those edges: the edge's row in
        `pairs` and the pore.
    """
    m = len(cells)
    a = np.concatenate([cells[:, i] for i, _ in _PAIRS])
    b = np.concatenate([cells[:, j] for _, j in _PAIRS])
    pore = np.tile(np.arange(m, dtype=np.int64), len(_PAIRS))
    real = (a >= 0) & (b >= 0)
    lo, hi, pore = np.minimum(a, b)[real], np.maximum(a, b)[real], pore[real]
    key = lo * n + hi
    edges, edge_of = np.unique(key, return_inverse=True)
    wet_around = np.bincount(edge_of, weights=~non_wetting[pore], minlength=len(edges))
    drained = wet_around == 0
    low = np.full(len(edges), np.inf)
    np.minimum.at(low, edge_of, pressure[pore])
    keep = np.flatnonzero(drained)
    remap = np.full(len(edges), -1, dtype=np.int64)
    remap[keep] = np.arange(len(keep))
    inc = remap[edge_of] >= 0
    pairs = np.stack([edges[keep] // n, edges[keep] % n], axis=1).astype(np.int64)
    return pairs, low[keep], remap[edge_of[inc]], pore[inc]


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
