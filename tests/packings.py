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


def periodic_packing(n, rng, periodic, *, side=1.0, spread=0.3):
    """Random spheres in a cube of `side` (m) periodic along `periodic` (e.g. "xy"):
    radii as in `random_packing` from nearest-image distances, kept 1 % off the walls
    of the other axes (no exact wall contacts)."""
    flags = tp.packing.periodic.periodic_axes(periodic)
    c = rng.uniform(0.0, side, (n, 3))
    size = np.where(flags, side, 4.0 * side)  # a walled axis never wraps at 4 sides
    d = cKDTree(c, boxsize=size).query(c, 2)[0][:, 1]
    r = 0.5 * d * rng.uniform(1.0 - spread, 1.0, n)
    touching = rng.random(n) < 0.5
    r[touching] = 0.5 * d[touching]
    walled = ~np.array(flags)
    if walled.any():
        r = np.minimum(r, 0.99 * np.minimum(c, side - c)[:, walled].min(axis=1))
    keep = r > 1e-3 * side
    return tp.Packing(c[keep], r[keep], [[0, 0, 0], [side] * 3], periodic=periodic)


def jittered_fcc(periodic, *, cells, jitter, radii, seed=8, a=1.0e-3):
    """A dense FCC lattice of `cells`^3 unit cells of side `a` (m), sites jittered by
    `jitter` of a, radii uniform in `radii` (times a), periodic along `periodic` and
    kept 1 % off the walls of the other axes."""
    rng = np.random.default_rng(seed)
    base = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]])
    g = np.stack(np.meshgrid(*[np.arange(cells)] * 3, indexing="ij"), -1).reshape(-1, 1, 3)
    c = ((g + base).reshape(-1, 3) + 0.25) * a + rng.uniform(-jitter, jitter, (4 * cells**3, 3)) * a
    side = cells * a
    wrap = np.array(tp.packing.periodic.periodic_axes(periodic))
    c[:, wrap] = np.mod(c[:, wrap], side)
    r = rng.uniform(*radii, len(c)) * a
    if not wrap.all():
        r = np.minimum(r, 0.99 * np.minimum(c, side - c)[:, ~wrap].min(axis=1))
    return tp.Packing(c, r, [[0, 0, 0], [side] * 3], periodic=periodic)
