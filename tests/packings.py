"""Random packings for tests, made without DEM so that they are quick and varied."""

import numpy as np
from scipy.spatial import cKDTree

import tetrapore as tp


def random_packing(n, rng, *, side=1.0, overlap=1.0, spread=0.3):
    """Random centres in a cube of `side` (m); each radius a fraction of half the
    nearest-neighbour distance, so mutual nearest neighbours touch when
    `overlap` is 1 and overlap by up to (overlap - 1) of it above 1."""
    c = rng.uniform(0.0, side, (n, 3))
    d = cKDTree(c).query(c, 2)[0][:, 1]
    r = 0.5 * d * rng.uniform(1.0 - spread, 1.0, n)
    touching = rng.random(n) < 0.5  # half the spheres reach their nearest neighbour
    r[touching] = 0.5 * d[touching]
    r *= overlap
    # Keep spheres off the walls by at least their radius (contacts allowed).
    r = np.minimum(r, np.minimum(c, side - c).min(axis=1))
    keep = r > 1e-3 * side
    return tp.Packing(c[keep], r[keep], [[0, 0, 0], [side, side, side]])
