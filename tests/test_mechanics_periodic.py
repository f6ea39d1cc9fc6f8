"""Capillary forces on the grains of periodic networks: copies fold onto their spheres."""

import numpy as np
import pytest

import tetrapore as tp
from packings import jittered_fcc, periodic_packing


def test_a_uniform_pressure_loads_no_grain_of_a_periodic_box():
    p = periodic_packing(400, np.random.default_rng(7), True)
    net = tp.PoreNetwork.from_packing(p)
    pressure = 1000.0
    state = np.full(net.n_pores, int(tp.Phase.WETTING), dtype=np.int8)
    f = tp.capillary_loads(
        net, state, np.full(net.n_pores, pressure), pn=pressure, pw=0.0, sigma=0.07
    )
    # Every grain's patches, its copies' included, tile its surface.
    area = 4 * np.pi * p.radii**2
    assert (np.linalg.norm(f.sphere_force, axis=1) <= 1e-12 * pressure * area).all()
    np.testing.assert_allclose(f.stress, -pressure * (1 - p.porosity) * np.eye(3), rtol=1e-12,
                               atol=1e-12 * pressure)


@pytest.fixture(scope="module")
def drained_xy():
    p = jittered_fcc("xy", cells=5, jitter=0.06, radii=(0.33, 0.355))
    net = tp.PoreNetwork.from_packing(p)
    return p, net, tp.capillary_forces(net, tp.drainage(net))


def test_forces_balance_and_rings_are_counted_once(drained_xy):
    _, net, f = drained_xy
    total = f.sphere_force.sum(axis=0) + f.wall_force.sum(axis=0)
    assert np.abs(total).max() <= 1e-12 * np.abs(f.sphere_force).sum()
    assert len(f.ring_pairs) > 0
    # One ring a pair of spheres at one relative shift, whatever copies hold it.
    s, im = net.vertex_sphere, net.vertex_image
    a, b = f.ring_pairs[:, 0], f.ring_pairs[:, 1]
    rel = im[b] - im[a]
    keys = {tuple(k) for k in np.column_stack([np.minimum(s[a], s[b]), np.maximum(s[a], s[b]),
                                               np.where((s[a] <= s[b])[:, None], rel, -rel)])}
    assert len(keys) == len(f.ring_pairs)


def test_periodic_forces_move_with_the_medium(drained_xy):
    p, _, f = drained_xy
    length = p.box[1] - p.box[0]
    moved = p.centres + np.array([0.37e-3, 2.21e-3, 0.0])
    moved[:, :2] = np.mod(moved[:, :2], length[:2])
    q = tp.Packing(moved, p.radii, p.box, periodic="xy")
    net = tp.PoreNetwork.from_packing(q)
    g = tp.capillary_forces(net, tp.drainage(net))
    scale = np.abs(f.sphere_force).max()
    np.testing.assert_allclose(g.sphere_force, f.sphere_force, rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(g.stress, f.stress, rtol=1e-9, atol=1e-12 * np.abs(f.stress).max())
    assert len(g.ring_pairs) == len(f.ring_pairs)
    assert g.chi == pytest.approx(f.chi, rel=1e-9)
    assert g.a_nw["total"] == pytest.approx(f.a_nw["total"], rel=1e-9)
