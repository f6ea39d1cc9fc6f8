"""Pressure loads of the pores on the grains and walls (issue 11): exact laws."""

import math

import numpy as np
import pytest
from scipy.spatial import cKDTree

import tetrapore as tp
from packings import random_packing
from tetrapore import _core

SIGMA = 0.0728


def _kernel(net, p):
    """The pressure loads alone (different pressures in one phase would add the menisci
    that must part them)."""
    packing = net.packing
    return _core.pressure_loads(
        packing.centres,
        packing.radii,
        np.ascontiguousarray(packing.box),
        net.pore_vertices,
        net.pore_neighbours,
        np.ascontiguousarray(p, dtype=np.float64),
        1,
    )


@pytest.fixture(scope="module")
def dem_network():
    packing = tp.generate_packing("culligan2004", 0.45, n=300, seed=4, progress=False)
    return tp.PoreNetwork.from_packing(packing)


def _uniform(net, p):
    """Loads of a uniform pressure p (Pa) on every pore, all one phase."""
    state = np.zeros(net.n_pores, dtype=np.int8)
    return tp.capillary_loads(net, state, np.full(net.n_pores, p), pn=p, pw=p, sigma=SIGMA)


def _networks(dem_network):
    rng = np.random.default_rng(7)
    yield "fcc", tp.PoreNetwork.from_packing(tp.fcc_packing(3, radius=0.5e-3))
    # Overlaps of up to 4 % of half the nearest distance, and touching pairs.
    yield "overlapping", tp.PoreNetwork.from_packing(random_packing(250, rng, overlap=1.04))
    yield "dem", dem_network


def test_uniform_pressure_puts_no_net_force_on_any_grain(dem_network):
    """The grains' patches (contact discs included) tile each grain's closed cell."""
    p = 1.0e4
    for name, net in _networks(dem_network):
        loads = _uniform(net, p)
        r = net.packing.radii
        worst = np.linalg.norm(loads.sphere_force, axis=1) / (p * 4 * math.pi * r**2)
        assert worst.max() < 1e-12, name
        box = net.packing.box
        side = box[1] - box[0]
        # Each wall carries p times its area, outwards; everything sums to zero.
        areas = np.repeat([side[1] * side[2], side[0] * side[2], side[0] * side[1]], 2)
        want = np.zeros((6, 3))
        want[np.arange(6), np.arange(6) // 2] = areas * np.tile([-1.0, 1.0], 3) * p
        np.testing.assert_allclose(loads.wall_force, want, atol=1e-12 * p * areas.max())
        assert np.abs(loads.net_force).max() < 1e-12 * p * areas.max(), name


def test_uniform_pressure_grain_stress_is_minus_p_solid_fraction(dem_network):
    """Love-Weber over the grain cells: -p (1 - porosity) I; with the fluid's -p porosity I,
    -p I."""
    p = 2.5e3
    for name, net in _networks(dem_network):
        loads = _uniform(net, p)
        box = net.packing.box
        volume = float(np.prod(box[1] - box[0]))
        solid = loads.sphere_volume.sum() / volume
        np.testing.assert_allclose(loads.stress, -p * solid * np.eye(3), atol=1e-12 * p)
        # The grain cells partition the solid: 1 - the network's porosity (exact for
        # pairs of overlapping spheres; three sharing a point are rare here).
        assert solid == pytest.approx(1.0 - net.porosity, abs=1e-9), name
        fluid = -p * net.porosity * np.eye(3)
        np.testing.assert_allclose(loads.stress + fluid, -p * np.eye(3), atol=1e-8 * p)
        assert loads.effective_pressure == pytest.approx(p, rel=1e-12)


def test_sphere_between_eight_octant_pores_gets_the_closed_form():
    """One sphere in a box: eight corner pores, the octants about its centre; the patch
    of an octant has the vector area (pi R^2 / 4) (sx, sy, sz)."""
    radius = 0.3
    packing = tp.Packing(np.array([[0.45, 0.5, 0.55]]), np.array([radius]), [[0] * 3, [1] * 3])
    net = tp.PoreNetwork.from_packing(packing)
    assert net.n_pores == 8
    p = 100.0 * (1.0 + np.arange(8.0))
    loads = _kernel(net, p)
    sign = np.zeros((8, 3))
    for k, cell in enumerate(net.pore_vertices):
        for w in cell[cell < 0]:
            sign[k, (-w - 1) // 2] = -1.0 if (-w - 1) % 2 == 0 else 1.0
    want = -(p[:, None] * sign).sum(axis=0) * math.pi * radius**2 / 4
    force = loads["sphere_force"][0]
    np.testing.assert_allclose(force, want, rtol=1e-13, atol=1e-13 * abs(want).max())
    # The grain's moment: -R times the octants' p int n n dA, symmetric, trace -R p A.
    moment = loads["sphere_moment"][0]
    np.testing.assert_allclose(moment, moment.T, atol=1e-13 * abs(moment).max())
    area = 4 * math.pi * radius**2 / 8
    assert np.trace(moment) == pytest.approx(-radius * (p * area).sum(), rel=1e-12)


def _fibonacci(k):
    i = np.arange(k) + 0.5
    phi, turn = np.arccos(1 - 2 * i / k), math.pi * (1 + 5**0.5) * i
    return np.stack([np.cos(turn) * np.sin(phi), np.sin(turn) * np.sin(phi), np.cos(phi)], 1)


def test_interior_pore_loads_against_surface_quadrature():
    """Pressure on the interior pores only, against points on each sphere located in the
    tetrahedra (no overlaps: the patches are the whole sphere surface in each region)."""
    rng = np.random.default_rng(3)
    c = rng.uniform(0.0, 1.0, (40, 3))
    d = cKDTree(c).query(c, 2)[0][:, 1]
    r = 0.5 * d * rng.uniform(0.5, 0.95, len(c))
    r = np.minimum(r, np.minimum(c, 1 - c).min(axis=1))
    net = tp.PoreNetwork.from_packing(tp.Packing(c, r, [[0] * 3, [1] * 3]))
    interior = (net.pore_vertices >= 0).all(axis=1)
    p = np.where(interior, rng.uniform(1.0, 2.0, net.n_pores), 0.0)
    force = _kernel(net, p)["sphere_force"]
    n = _fibonacci(40_000)
    want = np.zeros((len(c), 3))
    cells = net.pore_vertices[interior]
    corners = c[cells]  # (P, 4, 3)
    inverse = np.linalg.inv(np.transpose(corners[:, 1:] - corners[:, :1], (0, 2, 1)))
    for i in range(len(c)):
        x = c[i] + r[i] * n
        near = np.flatnonzero((cells == i).any(axis=1))  # no overlaps: only its own pores
        lam = np.einsum("pij,pkj->pki", inverse[near], x[None] - corners[near, :1])
        inside = (lam >= 0).all(axis=2) & (lam.sum(axis=2) <= 1)
        pk = p[interior][near]
        want[i] = -(pk[:, None, None] * inside[..., None] * n[None]).sum(axis=(0, 1))
        want[i] *= 4 * math.pi * r[i] ** 2 / len(n)
    scale = p.max() * 4 * math.pi * r[:, None] ** 2
    assert np.abs(force - want).max() < 1e-3 * scale.max()  # measured 1.4e-4
    assert np.abs(force - want).max() > 0  # quadrature is not exact


def test_moments_are_symmetric_without_overlaps():
    """Without contact discs the moment is -R int p n (x) n dA over the sphere: symmetric."""
    rng = np.random.default_rng(11)
    packing = random_packing(200, rng, overlap=0.95)
    net = tp.PoreNetwork.from_packing(packing)
    p = rng.uniform(0.0, 1e3, net.n_pores)
    m = _kernel(net, p)["sphere_moment"]
    scale = 1e3 * 4 * math.pi * packing.radii**3
    asym = np.abs(m - np.transpose(m, (0, 2, 1))).max(axis=(1, 2)) / scale
    assert asym.max() < 1e-12
