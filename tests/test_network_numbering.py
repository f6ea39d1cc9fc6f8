"""The cells of the regular triangulation are numbered along a Morton curve of
their spheres' mean centre, the same on any number of threads (docs/model.md,
network section)."""

import numpy as np
import pytest

from packings import random_packing
from tetrapore import _core


@pytest.fixture(scope="module")
def packing():
    # 25000 spheres: about 1.6e5 cells, enough for the sort to run in parts.
    return random_packing(25_000, np.random.default_rng(11), overlap=1.05)


def morton_keys(packing, cells):
    """Morton key of each cell's mean sphere centre (walls left out; 0 for a cell
    of walls only), 21 bits an axis."""
    box = packing.box
    real = cells >= 0
    centres = packing.centres[np.where(real, cells, 0)] * real[..., None]
    count = real.sum(1)[:, None]
    mean = np.where(count > 0, centres.sum(1) / np.maximum(count, 1), box[0])
    scale = ((1 << 21) - 1) / (box[1] - box[0])
    q = np.clip((mean - box[0]) * scale, 0, 2097151).astype(np.uint64)
    key = np.zeros(len(cells), np.uint64)
    for bit in range(21):
        for axis in range(3):
            key |= ((q[:, axis] >> np.uint64(bit)) & np.uint64(1)) << np.uint64(3 * bit + axis)
    return key


def test_numbering_is_the_same_on_one_two_and_three_threads(packing):
    box = np.ascontiguousarray(packing.box)
    one = _core.regular_triangulation(packing.centres, packing.radii, box, 1)
    assert len(one[0]) > 2 * 65536  # the sort runs in parts on two threads
    for threads in (2, 3):
        other = _core.regular_triangulation(packing.centres, packing.radii, box, threads)
        for a, b in zip(one, other, strict=True):
            assert np.array_equal(a, b)


def test_cells_follow_the_morton_curve(packing):
    box = np.ascontiguousarray(packing.box)
    cells, neighbours, _ = _core.regular_triangulation(packing.centres, packing.radii, box, 2)
    key = morton_keys(packing, cells)
    assert np.all(key[1:] >= key[:-1])
    # The neighbour relation is symmetric under the new numbering.
    c, k = np.nonzero(neighbours >= 0)
    back = neighbours[neighbours[c, k]]
    assert np.all((back == c[:, None]).sum(1) == 1)


def test_throats_are_the_same_on_one_and_two_threads(packing):
    box = np.ascontiguousarray(packing.box)
    cells, neighbours, _ = _core.regular_triangulation(packing.centres, packing.radii, box, 2)
    one = _core.network_topology(cells, neighbours, None, 1)
    two = _core.network_topology(cells, neighbours, None, 2)
    for a, b in zip(one, two, strict=True):
        assert np.array_equal(a, b)
    pores, vertices, _ = one
    # Each facet listed once, by its lower cell, and its vertices are those of both cells.
    assert np.all(pores[:, 0] < pores[:, 1]) and np.all(np.diff(pores[:, 0]) >= 0)
    assert 2 * len(pores) + np.count_nonzero(neighbours < 0) == neighbours.size
    for side in (0, 1):
        held = (cells[pores[:, side]][:, :, None] == vertices[:, None, :]).any(1)
        assert held.all()


def test_a_broken_neighbour_is_named_the_same_on_any_thread_count(packing):
    box = np.ascontiguousarray(packing.box)
    cells, neighbours, _ = _core.regular_triangulation(packing.centres, packing.radii, box, 2)
    bad = neighbours.copy()
    m = len(cells)
    # Two cells far apart break symmetry; the error names the lower one.
    for c in (m - 10, m // 3):
        k = int(np.argmax(bad[c] >= 0))
        bad[c, k] = (bad[c, k] + 1) % m
    for threads in (1, 2):
        with pytest.raises(ValueError, match=rf"neighbours\[{m // 3}, "):
            _core.network_topology(cells, bad, None, threads)
