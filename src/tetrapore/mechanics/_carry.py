"""Carrying a phase state from one pore network to the network of the moved grains.

The fluid moves with the grains: a pore of the new network whose four vertices
(spheres or walls) form a pore of the old one is that pore; a pore made by a
flip of the triangulation takes the phase of the old pore nearest by centroid
among those sharing a face with it (a flip replaces pores by pores on the same
faces); one sharing no face with an old pore takes the source of a neighbour
that has one. See docs/model.md, "Drainage coupled with the DEM".
"""

from __future__ import annotations

import numpy as np

#: The four faces of a cell whose vertices are sorted: the rows stay sorted.
_FACES = ((1, 2, 3), (0, 2, 3), (0, 1, 3), (0, 1, 2))


def _row_ids(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Integer ids of the rows of `a` and `b`, equal for equal rows (O(R log R))."""
    _, inverse = np.unique(np.concatenate([a, b]), axis=0, return_inverse=True)
    inverse = inverse.reshape(-1)
    return inverse[: len(a)], inverse[len(a) :]


def carry_source(old, new) -> np.ndarray:
    """(M_new,) the old pore each pore of `new` takes its phase from (-1: none found).

    Parameters
    ----------
    old, new : PoreNetwork
        The networks before and after the grains moved (same spheres, same order).
    """
    old_cells = np.sort(old.pore_vertices, axis=1)
    new_cells = np.sort(new.pore_vertices, axis=1)
    old_id, new_id = _row_ids(old_cells, new_cells)
    owner = np.full(len(old_cells) + len(new_cells), -1, dtype=np.int64)
    owner[old_id] = np.arange(len(old_cells))
    source = owner[new_id]
    flipped = np.flatnonzero(source < 0)
    if len(flipped):
        source[flipped] = _nearest_by_face(old, new, old_cells, new_cells[flipped], flipped)
    return _from_neighbours(new, source)


def _nearest_by_face(old, new, old_cells, cells, pores) -> np.ndarray:
    """For the new pores `pores` (cells sorted), the nearest old pore by centroid
    among those sharing a face with each (-1 where none does)."""
    old_faces = np.concatenate([old_cells[:, list(f)] for f in _FACES])
    old_owner = np.tile(np.arange(len(old_cells)), len(_FACES))
    faces = np.concatenate([cells[:, list(f)] for f in _FACES])
    pore_of = np.tile(pores, len(_FACES))
    old_fid, fid = _row_ids(old_faces, faces)
    order = np.argsort(old_fid, kind="stable")
    sorted_fid = old_fid[order]
    # A face bounds at most two pores: the candidates are the first two of its run.
    first = np.searchsorted(sorted_fid, fid, side="left")
    last = np.searchsorted(sorted_fid, fid, side="right")
    cand_new, cand_old = [], []
    for k in (0, 1):
        ok = first + k < last
        cand_new.append(pore_of[ok])
        cand_old.append(old_owner[order[first[ok] + k]])
    cand_new, cand_old = np.concatenate(cand_new), np.concatenate(cand_old)
    out = np.full(len(pores), -1, dtype=np.int64)
    if len(cand_new) == 0:
        return out
    dist = np.linalg.norm(old.pore_centroid[cand_old] - new.pore_centroid[cand_new], axis=1)
    # Nearest first, ties by old pore id: the first row of each new pore wins.
    pick = np.lexsort((cand_old, dist, cand_new))
    cand_new, cand_old = cand_new[pick], cand_old[pick]
    head = np.r_[True, cand_new[1:] != cand_new[:-1]]
    local = np.searchsorted(pores, cand_new[head])
    out[local] = cand_old[head]
    return out


def _from_neighbours(new, source) -> np.ndarray:
    """Pores without a source take that of a neighbour with one (the neighbour of
    lowest id), sweep by sweep until none changes."""
    a, b = new.throat_pores[:, 0], new.throat_pores[:, 1]
    while True:
        missing = source < 0
        give_ab = missing[b] & ~missing[a]
        give_ba = missing[a] & ~missing[b]
        takers = np.concatenate([b[give_ab], a[give_ba]])
        if len(takers) == 0:
            return source
        givers = np.concatenate([a[give_ab], b[give_ba]])
        pick = np.lexsort((givers, takers))
        takers, givers = takers[pick], givers[pick]
        head = np.r_[True, takers[1:] != takers[:-1]]
        source[takers[head]] = source[givers[head]]
