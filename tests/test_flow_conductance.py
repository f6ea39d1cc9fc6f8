"""The geometry of the conductances: dual centres and the throats' shares of their pores."""

import numpy as np
import pytest

import tetrapore as tp
from tetrapore import _core
from tetrapore.network import WALLS


@pytest.fixture(scope="module")
def net():
    p = tp.generate_packing(
        "culligan2004", 0.45, n=300, seed=3, start_friction=0.15, progress=False
    )
    return tp.PoreNetwork.from_packing(p)


def _shares(net, threads=0):
    p = net.packing
    return _core.throat_shares(
        p.centres,
        p.radii,
        np.ascontiguousarray(p.box),
        net.pore_centroid,
        net.pore_walls,
        net.throat_pores,
        net.throat_vertices,
        threads,
    )


def test_dual_centres_have_equal_power_and_lie_on_their_walls(net):
    p = net.packing
    box = p.box
    x = _core.dual_centres(p.centres, p.radii, np.ascontiguousarray(box), net.pore_vertices)
    assert np.isfinite(x).all()
    scale = (2 * p.radii.max()) ** 2
    for cell, point in zip(net.pore_vertices, x, strict=True):
        spheres = cell[cell >= 0]
        power = np.sum((p.centres[spheres] - point) ** 2, axis=1) - p.radii[spheres] ** 2
        assert np.ptp(power) <= 1e-9 * scale
        for code in cell[cell < 0]:
            axis, side = (-code - 1) // 2, (-code - 1) % 2
            assert point[axis] == box[side, axis]


def test_shares_tile_the_sphere_and_wall_surfaces_exactly(net):
    """Around every sphere centre the pyramids fill the full solid angle, and their wall
    faces tile the six walls: the surfaces add up to the spheres' and the box's."""
    _, sphere, wall = _shares(net)
    r = net.packing.radii[~net.hidden]
    span = net.box[1] - net.box[0]
    assert sphere.sum() == pytest.approx(4 * np.pi * np.sum(r**2), rel=1e-12)
    walls = 2 * (span[0] * span[1] + span[1] * span[2] + span[0] * span[2])
    assert wall.sum() == pytest.approx(walls, rel=1e-12)


def test_share_volumes_add_up_to_the_void_of_the_box(net):
    """The pyramids tile the box and the sectors add up to whole spheres; only where a
    sphere reaches past its pyramid is a share's void clamped at 0, which adds a little."""
    void, _, _ = _shares(net)
    r = net.packing.radii[~net.hidden]
    want = np.prod(net.box[1] - net.box[0]) - 4 / 3 * np.pi * np.sum(r**3)
    assert want <= void.sum() <= want * (1 + 1e-3)
    assert np.all(void[net.throat_area > 0] > 0)


def test_shares_do_not_depend_on_threads(net):
    for a, b in zip(_shares(net, 1), _shares(net, 2), strict=True):
        np.testing.assert_array_equal(a, b)


def test_wall_surface_only_on_throats_with_a_wall(net):
    _, _, wall = _shares(net)
    has_wall = (net.throat_vertices < 0).any(axis=1)
    assert np.all(wall[~has_wall] == 0) and np.all(wall[has_wall] > 0)
    codes = net.throat_vertices[wall > 0]
    assert set(codes[codes < 0].tolist()) == set(WALLS.values())


@pytest.mark.parametrize("length", ["dual", "centroid"])
@pytest.mark.parametrize("walls", ["no-slip", "free-slip"])
def test_conductances_are_their_formula_term_by_term(net, length, walls):
    """g = A_f R_h^2 / (2 mu L) with L the distance between the two pores' centres and
    R_h the share's void over its solid surface, each recomputed here from the kernels."""
    p, (i, j) = net.packing, net.throat_pores.T
    mu = 2.5e-3
    c = tp.throat_conductances(net, mu, length=length, walls=walls, threads=2)
    if length == "dual":
        centres = _core.dual_centres(p.centres, p.radii, np.ascontiguousarray(p.box),
                                     net.pore_vertices)
    else:
        centres = net.pore_centroid
    np.testing.assert_array_equal(c.length, np.linalg.norm(centres[i] - centres[j], axis=1))
    void, sphere, wall = _shares(net)
    surface = sphere + wall if walls == "no-slip" else sphere
    np.testing.assert_array_equal(c.solid_surface, surface)
    r_h = np.where(surface > 0, void / np.where(surface > 0, surface, 1.0), 0.0)
    np.testing.assert_array_equal(c.hydraulic_radius, r_h)
    np.testing.assert_array_equal(c.conductance, net.throat_area * r_h**2 / (2 * mu * c.length))
