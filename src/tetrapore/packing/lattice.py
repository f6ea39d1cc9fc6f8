"""Regular packings of equal touching spheres, with their closed-form geometry.

Used by tests (their pores and throats are known exactly) and by users as
reference media. Spheres on the outer layers touch the walls.
"""

from __future__ import annotations

import numpy as np

from tetrapore._validation import positive_number
from tetrapore.packing.packing import Packing


def _cells(cells) -> tuple[int, int, int]:
    c = np.broadcast_to(np.asarray(cells), (3,))
    if not np.issubdtype(c.dtype, np.integer) or np.any(c < 1):
        raise ValueError(f"cells must be one or three positive integers, got {cells!r}")
    return tuple(int(v) for v in c)


def fcc_packing(cells=2, radius: float = 1.0) -> Packing:
    """Face-centred cubic packing of touching spheres (porosity 1 - pi/sqrt(18) in bulk).

    Parameters
    ----------
    cells : int or (3,) ints
        Number of cubic unit cells (side ``2 sqrt(2) radius``) along x, y, z.
        Sites on the far faces are included, so the lattice is symmetric.
    radius : float
        Sphere radius (m).

    Returns
    -------
    Packing
        Box ``[-radius, L + radius]`` on each axis, so the outer spheres touch the walls.
    """
    nx, ny, nz = _cells(cells)
    r = positive_number(radius, "radius")
    half = np.sqrt(2.0) * r  # half the cubic cell side
    i, j, k = np.meshgrid(
        np.arange(2 * nx + 1), np.arange(2 * ny + 1), np.arange(2 * nz + 1), indexing="ij"
    )
    keep = (i + j + k) % 2 == 0
    centres = half * np.column_stack([i[keep], j[keep], k[keep]]).astype(float)
    hi = half * np.array([2 * nx, 2 * ny, 2 * nz], float)
    box = np.array([[-r, -r, -r], hi + r])
    return Packing(
        centres,
        np.full(len(centres), r),
        box,
        metadata={"lattice": "fcc", "cells": [nx, ny, nz], "radius": r},
    )


def simple_cubic_packing(cells=3, radius: float = 1.0) -> Packing:
    """Simple cubic packing of touching spheres (porosity 1 - pi/6 in bulk).

    Parameters
    ----------
    cells : int or (3,) ints
        Number of spheres along x, y, z.
    radius : float
        Sphere radius (m).
    """
    nx, ny, nz = _cells(cells)
    r = positive_number(radius, "radius")
    i, j, k = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
    centres = 2 * r * np.column_stack([i.ravel(), j.ravel(), k.ravel()]).astype(float)
    box = np.array([[-r, -r, -r], 2 * r * np.array([nx, ny, nz], float) - r])
    return Packing(
        centres,
        np.full(len(centres), r),
        box,
        metadata={"lattice": "simple cubic", "cells": [nx, ny, nz], "radius": r},
    )
