"""`tetrapore.imbibition` on real networks: closed forms and invariants of the path."""

import math

import numpy as np
import pytest

import tetrapore as tp
from packings import random_packing
from tetrapore.displacement import Phase
from tetrapore.network.pore_filling import filling_pressure, pore_body_radius


@pytest.fixture(scope="module")
def network():
    packing = random_packing(500, np.random.default_rng(9), side=5e-3, overlap=1.04)
    return tp.PoreNetwork.from_packing(packing)


@pytest.fixture(scope="module")
def dem_network():
    packing = tp.generate_packing("culligan2004", 0.45, n=300, seed=4, progress=False)
    return tp.PoreNetwork.from_packing(packing)


def regular_tetrahedra(network):
    """Pores whose four vertices are spheres that touch each other pairwise."""
    v = network.pore_vertices
    real = (v >= 0).all(axis=1)
    c, r = network.packing.centres, network.packing.radii
    ok = real.copy()
    for i in range(4):
        for j in range(i + 1, 4):
            d = np.linalg.norm(c[v[:, i] % len(r)] - c[v[:, j] % len(r)], axis=1)
            ok &= np.isclose(d, r[v[:, i] % len(r)] + r[v[:, j] % len(r)], rtol=1e-12)
    return np.flatnonzero(ok)


def test_closed_forms_of_the_regular_tetrahedral_pore():
    # FCC: its tetrahedral pores are regular tetrahedra of four touching spheres.
    R = 0.5e-3
    net = tp.PoreNetwork.from_packing(tp.fcc_packing(cells=2, radius=R))
    tet = regular_tetrahedra(net)
    assert len(tet) >= 8
    np.testing.assert_allclose(pore_body_radius(net)[tet], (math.sqrt(6) / 2 - 1) * R, rtol=1e-12)
    sigma = 0.0728
    p_in = filling_pressure(net, sigma, 0.0, "inscribed")[tet] * R / sigma
    np.testing.assert_allclose(p_in, 2 / (math.sqrt(6) / 2 - 1), rtol=1e-12)  # 8.899
    r1 = (1 / math.cos(math.radians(30)) - 1) * R
    r2 = math.tan(math.radians(30)) * R - r1
    p_rings = filling_pressure(net, sigma, 0.0, "rings")[tet] * R / sigma
    np.testing.assert_allclose(p_rings, R / r1 - R / r2, rtol=1e-9)  # 4.098
    np.testing.assert_allclose(p_rings, 4.098, atol=5e-4)
    p_yade = filling_pressure(net, sigma, 0.0, "yade")[tet] * R / sigma
    np.testing.assert_allclose(p_yade, 1 / (math.sqrt(6) / 2 - 1), rtol=1e-12)


def test_rings_meet_later_with_a_larger_contact_angle():
    R = 0.5e-3
    net = tp.PoreNetwork.from_packing(tp.fcc_packing(cells=2, radius=R))
    tet = regular_tetrahedra(net)
    p = [filling_pressure(net, 0.0728, math.radians(t), "rings")[tet[0]] for t in (0, 20, 40)]
    assert p[0] > p[1] > p[2] > 0


@pytest.mark.parametrize("films", [True, False])
def test_imbibition_from_the_wetting_state_changes_nothing(network, films):
    wet = np.zeros(network.n_pores, np.int8)
    res = tp.imbibition(network, wet, pc_start=500.0, films=films, snap_off=False)
    assert not np.isfinite(res.filling_pc).any() and len(res.trapped_nw) == 0
    np.testing.assert_array_equal(res.sw, [1.0])
    np.testing.assert_array_equal(res.state, res.initial_state)


@pytest.mark.parametrize(
    ("criterion", "films"), [("rings", True), ("inscribed", True), ("yade", True), ("rings", False)]
)
def test_main_imbibition_after_primary_drainage(dem_network, criterion, films):
    net = dem_network
    drained = tp.drainage(net)
    opts = {"criterion": criterion, "films": films, "snap_off": False}
    res = tp.imbibition(net, drained, pressures=None, **opts)
    # Sw never decreases as Pc falls, stays in [0, 1], starts where drainage ended.
    assert np.all(np.diff(res.sw) >= -1e-15) and res.sw.min() >= 0 and res.sw.max() <= 1
    w = np.where(res.counted, net.pore_void_volume, 0.0)
    wet0 = np.isin(res.initial_state, (Phase.WETTING, Phase.TRAPPED_WETTING))
    assert w[wet0].sum() / w.sum() == pytest.approx(drained.residual_sw, abs=1e-12)
    assert res.sw[0] >= drained.residual_sw - 1e-12  # pores past their threshold fill at once
    assert np.all(np.diff(res.pc) < 0)
    # A cut-off non-wetting pore never fills; a filled pore was non-wetting.
    trapped = res.state == Phase.TRAPPED_NON_WETTING
    assert not np.isfinite(res.filling_pc[trapped]).any()
    filled = np.isfinite(res.filling_pc)
    assert (drained.state[filled] == Phase.NON_WETTING).all()
    # Pores fill at their own threshold or below it (never above), the running minimum.
    fill = filling_pressure(net, 0.0728, 0.0, criterion)
    assert np.all(res.filling_pc[filled] <= fill[filled] * (1 + 1e-12))
    # The residual non-wetting saturation is what the states say.
    nw = np.isin(res.state, (Phase.NON_WETTING, Phase.TRAPPED_NON_WETTING))
    assert res.residual_nw == pytest.approx(w[nw].sum() / w.sum(), abs=1e-12)
    assert res.sw[-1] == pytest.approx(1 - res.residual_nw, abs=1e-12)
    # Stepped at every distinct filling Pc equals continuous, state by state.
    levels = np.unique(res.filling_pc[filled])[::-1]
    stepped = tp.imbibition(net, drained, pressures=levels, **opts)
    for k in range(0, len(levels), max(1, len(levels) // 20)):
        np.testing.assert_array_equal(stepped.state_at(levels[k]), res.state_at(levels[k]))
    np.testing.assert_allclose(stepped.sw, res.sw[1:] if res.pc[0] > levels[0] else res.sw)


def test_drainage_after_imbibition_keeps_the_cut_off_clusters(dem_network):
    net = dem_network
    drained = tp.drainage(net)
    imbibed = tp.imbibition(net, drained, snap_off=False)
    again = tp.drainage(net, initial=imbibed, pc_start=float(imbibed.pc[-1]))
    # Non-wetting phase cut off at the end of imbibition is non-wetting after it:
    # still cut off, or met again by the advancing phase; never drained.
    cut = imbibed.state == Phase.TRAPPED_NON_WETTING
    assert np.isin(again.state[cut], (Phase.TRAPPED_NON_WETTING, Phase.NON_WETTING)).all()
    assert (again.initial_state[cut] == Phase.TRAPPED_NON_WETTING).all()
    assert again.sw[0] == pytest.approx(imbibed.sw[-1], abs=1e-12)
    assert np.all(np.diff(again.sw) <= 1e-15)


def test_bad_imbibition_calls(network):
    wet = np.zeros(network.n_pores, np.int8)
    with pytest.raises(ValueError, match="pc_start"):
        tp.imbibition(network, wet)
    with pytest.raises(ValueError, match="criterion"):
        tp.imbibition(network, wet, pc_start=1.0, criterion="nope", snap_off=False)
    with pytest.raises(ValueError, match="decrease"):
        tp.imbibition(network, wet, pc_start=10.0, pressures=[1.0, 2.0], snap_off=False)


def test_snap_off_of_the_equilateral_throat():
    # Three touching equal circles, theta = 0: neighbouring corner menisci
    # touch when the triangle of their centres has side 2r: r^2 - 10 R r + R^2
    # = 0, r = (5 - 2 sqrt 6) R, Pc R / sigma = 9.899 (the thread entered at 11.320).
    from tetrapore.network.snap_off import snap_off_pressure, snap_off_radius

    R = 0.5e-3
    net = tp.PoreNetwork.from_packing(tp.fcc_packing(cells=2, radius=R))
    v = net.throat_vertices
    c, r = net.packing.centres, net.packing.radii
    real = (v >= 0).all(axis=1)
    touching = real.copy()
    for i, j in ((0, 1), (1, 2), (0, 2)):
        d = np.linalg.norm(c[v[:, i] % len(r)] - c[v[:, j] % len(r)], axis=1)
        touching &= np.isclose(d, 2 * R, rtol=1e-12)
    eq = np.flatnonzero(touching)
    assert len(eq) > 20
    np.testing.assert_allclose(snap_off_radius(net)[eq], (5 - 2 * math.sqrt(6)) * R, rtol=1e-10)
    p = snap_off_pressure(net, 0.0728, model="section")[eq] * R / 0.0728
    np.testing.assert_allclose(p, 1 / (5 - 2 * math.sqrt(6)), rtol=1e-10)  # 9.899
    # Below the entry pressure, and later (lower) with a larger contact angle.
    pe = net.entry_pressure(0.0728)[eq] * R / 0.0728
    assert np.all(p < pe)
    wetter = snap_off_pressure(net, 0.0728, math.radians(30), model="section")[eq]
    assert np.all(wetter * R / 0.0728 < p)
    # The rings of the three contacts meet at a filling angle of 30 degrees:
    # r1 = (sec 30 - 1) R, r2 = tan 30 R - r1, Pc R / sigma = 1/r1 - 1/r2 = 4.098,
    # as in the regular tetrahedral pore, well after the section's arcs touch.
    r1 = 1 / math.cos(math.radians(30)) - 1
    r2 = math.tan(math.radians(30)) - r1
    rings = snap_off_pressure(net, 0.0728)[eq] * R / 0.0728
    np.testing.assert_allclose(rings, 1 / r1 - 1 / r2, rtol=1e-9)
    assert np.all(rings < p)


def test_ring_snap_off_never_runs_ahead_of_ring_filling(dem_network):
    # A pore's rings meet first where the rings of one of its faces do, so a
    # throat's rings meet at or below both its pores' ring thresholds; with
    # the "rings" criterion snap-off by rings changes nothing.
    from tetrapore.network.snap_off import ring_meeting_curvature

    net = dem_network
    kt = ring_meeting_curvature(net)
    fill = filling_pressure(net, 0.0728, 0.0, "rings") / 0.0728
    a, b = net.throat_pores.T
    has = np.isfinite(kt)
    assert has.mean() > 0.2
    assert np.all(kt[has] <= fill[a[has]] * (1 + 1e-12))
    assert np.all(kt[has] <= fill[b[has]] * (1 + 1e-12))
    drained = tp.drainage(net)
    with_rings = tp.imbibition(net, drained)
    without = tp.imbibition(net, drained, snap_off=False)
    assert with_rings.snap_off == "rings"
    np.testing.assert_array_equal(with_rings.state, without.state)
    assert not np.isfinite(with_rings.snap_pc).any()
    # With YADE's lower pore thresholds (sigma / R_ins) the rings do snap
    # throats off, and the cut-off phase can only grow.
    yade = tp.imbibition(net, drained, criterion="yade")
    assert np.isfinite(yade.snap_pc).sum() > 0
    assert (
        yade.residual_nw
        >= tp.imbibition(net, drained, criterion="yade", snap_off=False).residual_nw
    )


def test_engine_on_a_real_network_equals_the_literal_simulation(dem_network):
    # The real thresholds (rings filling, snap-off) through the engine and
    # through the literal event-by-event simulation of the brute-force test.
    from test_displacement_bruteforce import FakeNetwork
    from test_displacement_imbibition import brute_imbibition
    from tetrapore.network.snap_off import snap_off_pressure

    net = dem_network
    drained = tp.drainage(net)
    res = tp.imbibition(net, drained, snap_off="section")
    fake = FakeNetwork(
        net.throat_pores, net.entry_pressure(), net.pore_void_volume, net.pore_centroid,
        net.pore_walls, net.box,
    )  # fmt: skip
    role = tp.BoundaryConditions.from_walls(net).roles()
    nw0 = drained.state == Phase.NON_WETTING
    fill = filling_pressure(net, 0.0728, 0.0, "rings")
    snap = snap_off_pressure(net, 0.0728, 0.0, "section")
    filling, snap_pc, trap = brute_imbibition(
        fake, role, nw0, fill, snap, np.isfinite(fake.pe), res.pc_start
    )
    np.testing.assert_array_equal(res.filling_pc, filling)
    np.testing.assert_array_equal(res.snap_pc, snap_pc)
    trapped = ~np.isnan(trap)
    np.testing.assert_array_equal(res.trapped_nw.pore_cluster >= 0, trapped)
    assert np.isfinite(snap_pc).sum() > 10 and trapped.sum() > 5
    # Snap-off traps non-wetting phase: more of it than without.
    without = tp.imbibition(net, drained, snap_off=False)
    assert res.residual_nw >= without.residual_nw


def _ring_by_meridian_radius(Ri, Rj, D, theta, r):
    """Independent toroidal ring: meridian circle of radius r whose centre is at
    distances sqrt(R^2 + r^2 + 2 R r cos(theta)) from both centres; returns
    (curvature 1/r - 1/neck, half filling angle on sphere i)."""
    di = math.sqrt(Ri**2 + r**2 + 2 * Ri * r * math.cos(theta))
    dj = math.sqrt(Rj**2 + r**2 + 2 * Rj * r * math.cos(theta))
    a = (di**2 - dj**2 + D**2) / (2 * D)
    h = math.sqrt(di**2 - a**2)
    gamma = math.acos(min(1.0, (Ri**2 + di**2 - r**2) / (2 * Ri * di)))
    return 1 / r - 1 / (h - r), math.atan2(h, a) - gamma


@pytest.mark.parametrize("theta_deg", [0.0, 25.0])
def test_rings_meet_where_an_independent_ring_model_says(theta_deg):
    # Three mutually touching spheres of unequal radii and a fourth one away:
    # the pore's ring curvature is the largest over its spheres of the
    # curvature at which two rings on that sphere, solved here by meridian
    # radius with scipy, have filling angles adding up to the angle there.
    from scipy.optimize import brentq

    theta = math.radians(theta_deg)
    R = np.array([1.0, 1.5, 0.7, 1.2]) * 1e-3
    c = np.zeros((4, 3))
    c[1] = [R[0] + R[1], 0, 0]
    d02, d12 = R[0] + R[2], R[1] + R[2]
    x = (d02**2 - d12**2 + c[1, 0] ** 2) / (2 * c[1, 0])
    c[2] = [x, math.sqrt(d02**2 - x**2), 0]
    c[3] = [0.9e-3, 0.6e-3, 2.2e-3]
    c += 4e-3
    box = np.array([[0.0] * 3, [9e-3] * 3])
    from tetrapore import _core

    _, kappa = _core.pore_filling(c, R, box, np.array([[0, 1, 2, 3]]), theta, True, 1)

    def meeting(i, j, k):
        def beta_at(jj, kap):
            dist = np.linalg.norm(c[jj] - c[i])

            def f(r):
                return _ring_by_meridian_radius(R[i], R[jj], dist, theta, r)[0] - kap

            lo = 1e-9 * R[i]
            hi = lo
            while f(hi) > 0:  # the ring grows until its curvature comes down to kap
                lo, hi = hi, 2 * hi
            r = brentq(f, lo, hi, xtol=1e-20, rtol=1e-15)
            return _ring_by_meridian_radius(R[i], R[jj], dist, theta, r)[1]

        u, w = c[j] - c[i], c[k] - c[i]
        alpha = math.acos(np.dot(u, w) / np.linalg.norm(u) / np.linalg.norm(w))

        def g(kap):
            return beta_at(j, kap) + beta_at(k, kap) - alpha

        return brentq(g, 0.5 / R.max(), 200 / R.min(), xtol=1e-12, rtol=1e-13)

    expect = max(meeting(0, 1, 2), meeting(1, 0, 2), meeting(2, 0, 1))
    assert kappa[0] == pytest.approx(expect, rel=1e-9)


def _wall_ring_by_meridian_radius(R, h, theta, r):
    """Independent toroidal ring between a sphere (radius R, centre h from a
    wall) and the wall: meridian circle of radius r whose centre is r cos(theta)
    from the plane and sqrt(R^2 + r^2 + 2 R r cos(theta)) from the sphere's
    centre; returns (curvature 1/r - 1/neck, half filling angle on the sphere,
    radius of the contact line on the wall)."""
    d = math.sqrt(R**2 + r**2 + 2 * R * r * math.cos(theta))
    down = h - r * math.cos(theta)  # from the sphere's centre toward the wall
    across = math.sqrt(d**2 - down**2)
    gamma = math.acos(min(1.0, (R**2 + d**2 - r**2) / (2 * R * d)))
    return 1 / r - 1 / (across - r), math.atan2(across, down) - gamma, across - r * math.sin(theta)


def _radius_at(curvature_of_r, kappa, scale):
    """The meridian radius at which a ring's curvature comes down to kappa."""
    from scipy.optimize import brentq

    lo = hi = 1e-9 * scale
    while curvature_of_r(hi) > kappa:
        lo, hi = hi, 2 * hi
    return brentq(lambda r: curvature_of_r(r) - kappa, lo, hi, xtol=1e-20, rtol=1e-15)


def _wall_meeting(R, feet, theta):
    """Curvature at which the wall rings of two spheres touching a wall, their
    feet `feet` apart, touch on the wall (their contact lines' radii add up)."""
    from scipy.optimize import brentq

    def reach(i, kap):
        def ring(r):
            return _wall_ring_by_meridian_radius(R[i], R[i], theta, r)

        return ring(_radius_at(lambda r: ring(r)[0], kap, R[i]))[2]

    return brentq(
        lambda kap: reach(0, kap) + reach(1, kap) - feet, 0.2 / max(R), 200 / min(R),
        xtol=1e-12, rtol=1e-13,
    )  # fmt: skip


def _one_pore(centres, radii, cell, theta, side=10e-3):
    from tetrapore import _core

    box = np.array([[0.0] * 3, [side] * 3])
    c = np.asarray(centres, dtype=np.float64).reshape(-1, 3)
    r = np.asarray(radii, dtype=np.float64)
    return _core.pore_filling(c, r, box, np.array([cell]), theta, True, 1)[1][0]


def test_sphere_wall_rings_meeting_in_a_corner():
    # A sphere touching the walls x = 0 and y = 0: its two wall rings meet on it
    # at filling angles of 45 degrees; theta = 0 in closed form, r1 = (3 - 2
    # sqrt 2) R and neck (4 sqrt 2 - 5) R, so Pc R / sigma = 4.30602.
    R = 1e-3
    cell = [0, -1, -3, -5]  # the sphere, walls x lo, y lo, z lo (5 R away)
    kappa = _one_pore([R, R, 5 * R], [R], cell, 0.0)
    expect = (3 + 2 * math.sqrt(2)) - (4 * math.sqrt(2) + 5) / 7
    assert kappa * R == pytest.approx(expect, rel=1e-12)
    assert expect == pytest.approx(4.306019, abs=1e-6)
    theta = math.radians(30)
    kappa = _one_pore([R, R, 5 * R], [R], cell, theta)
    r = _radius_at(lambda r: _wall_ring_by_meridian_radius(R, R, theta, r)[0], kappa, R)
    assert _wall_ring_by_meridian_radius(R, R, theta, r)[1] == pytest.approx(math.pi / 4, rel=1e-9)
    # Touching to round-off (a hair off one wall, a hair into the other): the same.
    near = _one_pore([R * (1 + 1e-15), R * (1 - 1e-13), 5 * R], [R], cell, 0.0)
    assert near * R == pytest.approx(expect, rel=1e-6)
    # The same corner in metres and in micrometres: the curvature scales.
    assert _one_pore([1.0, 1.0, 5.0], [1.0], cell, theta, side=10.0) == pytest.approx(
        kappa * R, rel=1e-12
    )


@pytest.mark.parametrize("theta_deg", [0.0, 25.0])
def test_a_sphere_sphere_ring_meets_a_sphere_wall_ring(theta_deg):
    # Two touching spheres of radii 1 and 0.6 mm on the wall z = 0: on each
    # sphere the ring with the other sphere and the ring with the wall meet
    # where their filling angles add up to the angle between the two contacts;
    # the pore fills at the larger of the two spheres' curvatures.
    from scipy.optimize import brentq

    theta = math.radians(theta_deg)
    R = np.array([1.0, 0.6]) * 1e-3
    dx = 2 * math.sqrt(R[0] * R[1])  # feet apart when both touch the wall and each other
    c = np.array([[4e-3, 4e-3, R[0]], [4e-3 + dx, 4e-3, R[1]]])
    kappa = _one_pore(c, R, [0, 1, -5, -2], theta)  # walls z lo (touched) and x hi (far)

    def on_sphere(i):
        j = 1 - i
        u = (c[j] - c[i]) / np.linalg.norm(c[j] - c[i])
        alpha = math.acos(-u[2])  # between the contact with j and the wall below

        def g(kap):
            def ss(r):
                return _ring_by_meridian_radius(R[i], R[j], R[0] + R[1], theta, r)

            def sw(r):
                return _wall_ring_by_meridian_radius(R[i], R[i], theta, r)

            r_ss = _radius_at(lambda r: ss(r)[0], kap, R[i])
            r_sw = _radius_at(lambda r: sw(r)[0], kap, R[i])
            return ss(r_ss)[1] + sw(r_sw)[1] - alpha

        return brentq(g, 0.5 / R.max(), 200 / R.min(), xtol=1e-12, rtol=1e-13)

    # The two wall rings meet on the wall too, beneath the spheres' contact
    # (first, here: the pore fills at the largest of the three).
    on_wall = _wall_meeting(R, dx, theta)
    assert on_wall > max(on_sphere(0), on_sphere(1))
    assert kappa == pytest.approx(max(on_sphere(0), on_sphere(1), on_wall), rel=1e-9)


@pytest.mark.parametrize("theta_deg", [0.0, 25.0])
def test_two_wall_rings_meet_on_the_wall(theta_deg):
    # Spheres of radii 1 and 0.6 mm on the wall z = 0, 0.3 mm apart: no ring
    # between them, and one ring each on the wall, whose contact lines there
    # (circles about the feet) touch when their radii add up to the feet's
    # distance at one curvature.
    theta = math.radians(theta_deg)
    R = np.array([1.0, 0.6]) * 1e-3
    dx = math.sqrt((R[0] + R[1] + 0.3e-3) ** 2 - (R[0] - R[1]) ** 2)
    c = np.array([[3e-3, 4e-3, R[0]], [3e-3 + dx, 4e-3, R[1]]])
    kappa = _one_pore(c, R, [0, 1, -5, -2], theta)
    assert kappa == pytest.approx(_wall_meeting(R, dx, theta), rel=1e-9)
    # Off the wall by round-off, the same; lifted off it, the spheres have no
    # rings at all: the pore falls back.
    hair = _one_pore(c * np.array([1, 1, 1 + 1e-15]), R, [0, 1, -5, -2], theta)
    assert hair == pytest.approx(kappa, rel=1e-6)
    lifted = c + np.array([0, 0, 0.01e-3])
    assert math.isnan(_one_pore(lifted, R, [0, 1, -5, -2], theta))


def test_going_on_from_a_state_of_an_imbibition_changes_nothing(dem_network):
    net = dem_network
    drained = tp.drainage(net)
    full = tp.imbibition(net, drained)
    filled = np.isfinite(full.filling_pc)
    levels = np.unique(full.filling_pc[filled])[::-1]
    for p1 in levels[[len(levels) // 3, 2 * len(levels) // 3]]:
        from tetrapore.displacement._cycle import _Snapshot

        start = _Snapshot(full.state_at(p1), None, full.trapped_nw, full.cut_at(p1))
        rest = tp.imbibition(net, start, pc_start=p1)
        np.testing.assert_array_equal(rest.state, full.state)
        later = full.filling_pc < p1
        np.testing.assert_array_equal(rest.filling_pc[later], full.filling_pc[later])
        assert rest.residual_nw == pytest.approx(full.residual_nw, abs=1e-12)


def test_cycle_primary_main_imbibition_secondary_drainage_and_a_scanning_loop(dem_network):
    net = dem_network
    primary = tp.drainage(net)
    pmax = float(primary.pc[-1])
    cyc = tp.cycle(net, [pmax, 0.0, pmax])
    d0, imb, d2 = cyc.branches
    assert [b.direction for b in cyc.branches] == ["drainage", "imbibition", "drainage"]
    # The primary branch is the primary drainage.
    np.testing.assert_array_equal(d0.result.state, primary.state)
    assert cyc.residual_sw == pytest.approx(primary.residual_sw, abs=1e-12)
    # Main imbibition is the imbibition from the end of primary drainage, to Pc = 0.
    direct = tp.imbibition(net, primary)
    np.testing.assert_array_equal(imb.state_at(0.0), direct.state_at(0.0))
    assert cyc.residual_nw == pytest.approx(1 - imb.sw[-1], abs=1e-12)
    # Each branch is monotone and starts where the one before ended (at its
    # reversal, before any threshold passed there at once); secondary
    # drainage never drains cut-off non-wetting phase (it stays non-wetting).
    assert np.all(np.diff(d0.sw) <= 1e-15) and np.all(np.diff(imb.sw) >= -1e-15)
    assert np.all(np.diff(d2.sw) <= 1e-15)
    cut = imb.state_at(0.0) == Phase.TRAPPED_NON_WETTING
    assert cut.any()
    assert np.isin(d2.state_at(pmax)[cut], (Phase.TRAPPED_NON_WETTING, Phase.NON_WETTING)).all()
    for before, after in ((d0, imb), (imb, d2)):
        w = np.where(after.result.counted, after.result.pore_volume, 0.0)
        wet = np.isin(after.result.initial_state, (Phase.WETTING, Phase.TRAPPED_WETTING))
        assert w[wet].sum() / w.sum() == pytest.approx(before.sw[-1], abs=1e-12)
    # A scanning loop from half way down the imbibition.
    mid = 0.5 * pmax
    scan = tp.cycle(net, [pmax, mid, pmax])
    np.testing.assert_array_equal(scan.branches[1].state_at(mid), imb.state_at(mid))
    assert scan.branches[1].sw[-1] == pytest.approx(imb.sw[imb.pc >= mid][-1], abs=1e-12)
    with pytest.raises(ValueError, match="above"):
        tp.cycle(net, [pmax, 0.0, -1.0])
    with pytest.raises(ValueError, match="> 0"):
        tp.cycle(net, [0.0])


def test_cycle_writes_its_branches(dem_network, tmp_path):
    cyc = tp.cycle(dem_network, [2000.0, 0.0])
    cyc.to_csv(tmp_path / "cycle.csv")
    rows = (tmp_path / "cycle.csv").read_text().splitlines()
    assert rows[0] == "branch,direction,pc_pa,p_star,sw"
    assert len(rows) == 1 + sum(len(b.pc) for b in cyc.branches)
    ax = cyc.plot()
    assert len(ax.lines) == 2
    assert "2 branches" in cyc.summary()


def test_without_films_on_a_real_network_equals_the_literal_simulation(dem_network):
    # Without films the wetting phase advances from the outlet pore by pore;
    # wetting clusters trapped by the drainage wait until it meets them.
    from test_displacement_bruteforce import FakeNetwork
    from test_displacement_imbibition import brute_without_films

    net = dem_network
    drained = tp.drainage(net)
    res = tp.imbibition(net, drained, films=False)
    assert res.snap_off == "off" and not np.isfinite(res.snap_pc).any()
    fake = FakeNetwork(
        net.throat_pores, net.entry_pressure(), net.pore_void_volume, net.pore_centroid,
        net.pore_walls, net.box,
    )  # fmt: skip
    role = tp.BoundaryConditions.from_walls(net).roles()
    nw0 = drained.state == Phase.NON_WETTING
    fill = filling_pressure(net, 0.0728, 0.0, "rings")
    filling, rejoin, trap, cut_off_w = brute_without_films(
        fake, role, nw0, fill, np.isfinite(fake.pe), res.pc_start
    )
    np.testing.assert_array_equal(res.filling_pc, filling)
    np.testing.assert_array_equal(res.trapped_nw.pore_cluster >= 0, ~np.isnan(trap))
    # The wetting clusters cut off at the start are the drainage's trapped ones,
    # with their trapping pressures, and rejoin when the literal simulation says.
    trapped_w = drained.state == Phase.TRAPPED_WETTING
    np.testing.assert_array_equal(res.trapped.pore_cluster >= 0, trapped_w)
    np.testing.assert_array_equal(cut_off_w, trapped_w)
    wl = res.trapped.pore_cluster
    np.testing.assert_array_equal(res.rejoin_pc[wl[trapped_w]], rejoin[trapped_w])
    np.testing.assert_array_equal(
        res.trapped.pc_trap[wl[trapped_w]],
        drained.trapped.pc_trap[drained.trapped.pore_cluster[trapped_w]],
    )
    assert trapped_w.sum() > 5 and np.isfinite(res.rejoin_pc).any()
    # At any Pc: a trapped wetting pore not yet met holds its drainage pressure.
    mid = float(np.median(res.filling_pc[np.isfinite(res.filling_pc)]))
    state = res.state_at(mid)
    waiting = np.flatnonzero(state == Phase.TRAPPED_WETTING)
    assert waiting.size and (res.rejoin_pc[wl[waiting]] < mid).all()
    p = res.phase_pressure(mid)
    np.testing.assert_allclose(p[waiting], mid - res.trapped.pc_trap[wl[waiting]], rtol=1e-12)
    # Sw along the branch follows from the states.
    w = np.where(res.counted, net.pore_void_volume, 0.0)
    for pc, sw in zip(
        res.pc[:: max(1, len(res.pc) // 10)], res.sw[:: max(1, len(res.pc) // 10)], strict=True
    ):
        wet = np.isin(res.state_at(pc), (Phase.WETTING, Phase.TRAPPED_WETTING))
        assert sw == pytest.approx(w[wet].sum() / w.sum(), abs=1e-12)


def test_a_cycle_without_films_carries_the_trapped_wetting_phase(dem_network):
    net = dem_network
    pmax = float(tp.drainage(net).pc[-1])
    cyc = tp.cycle(net, [pmax, 0.0, pmax], films=False)
    imb, d2 = cyc.branches[1], cyc.branches[2]
    assert not imb.result.films
    # Wetting clusters the imbibition never met are trapped at the start of the
    # secondary drainage, with the trapping pressure of the primary one.
    waiting = imb.state_at(0.0) == Phase.TRAPPED_WETTING
    assert waiting.any()
    assert (d2.result.initial_state[waiting] == Phase.TRAPPED_WETTING).all()
    wl, wl2 = imb.result.trapped.pore_cluster, d2.result.trapped.pore_cluster
    np.testing.assert_array_equal(
        d2.result.trapped.pc_trap[wl2[waiting]], imb.result.trapped.pc_trap[wl[waiting]]
    )
    # Going on from a state of the branch changes nothing.
    from tetrapore.displacement._cycle import _Snapshot

    full = imb.result
    levels = np.unique(full.filling_pc[np.isfinite(full.filling_pc)])[::-1]
    p1 = levels[len(levels) // 2]
    start = _Snapshot(full.state_at(p1), full.trapped, full.trapped_nw, full.cut_at(p1))
    rest = tp.imbibition(net, start, pc_start=p1, films=False)
    np.testing.assert_array_equal(rest.state, full.state)
    later = full.filling_pc < p1
    np.testing.assert_array_equal(rest.filling_pc[later], full.filling_pc[later])
    with pytest.raises(ValueError, match="films"):
        tp.imbibition(net, cyc.branches[0].result, films=False, snap_off=True)


def test_a_stepped_cycle_samples_the_continuous_one(dem_network):
    """Each branch in steps ends in the states of the continuous branch at its step pressures."""
    net = dem_network
    pmax = float(tp.drainage(net).pc[-1])
    reversals = [pmax, 0.25 * pmax, 0.8 * pmax, 0.0]
    cont = tp.cycle(net, reversals)
    stepped = tp.cycle(net, reversals, steps=7)
    for b, c in zip(stepped.branches, cont.branches, strict=True):
        assert b.direction == c.direction
        assert b.pc.shape == (8,)
        np.testing.assert_allclose(b.pc, np.linspace(b.pc_start, b.pc_end, 8), rtol=1e-15)
        for p, sw in zip(b.pc, b.sw, strict=True):
            np.testing.assert_array_equal(b.state_at(p), c.state_at(p))
            # The continuous curve's step function at p: the last point reached.
            reached = c.pc <= p if c.direction == "drainage" else c.pc >= p
            assert sw == pytest.approx(c.sw[reached][-1], abs=1e-12)
    assert stepped.residual_nw == pytest.approx(cont.residual_nw, abs=1e-12)
    for bad in (0, -3, 2.5, True):
        with pytest.raises(ValueError, match="steps must be a positive integer"):
            tp.cycle(net, [pmax, 0.0], steps=bad)


def test_drainage_after_a_forced_imbibition(dem_network):
    # Reversals below Pc = 0 are valid (forced imbibition). Nothing drains below
    # 0, so a drainage branch from there starts in the state of the reversal,
    # and one that stays below 0 leaves it unchanged; continuous and stepped.
    # (Which phase each pore holds: the drainage calls the wetting phase the
    # films left cut off trapped.)
    from tetrapore.displacement.phases import WETTING_PHASES

    def wet(state):
        return np.isin(state, WETTING_PHASES)

    net = dem_network
    pmax = float(tp.drainage(net).pc[-1])
    for steps in (None, 4):
        up = tp.cycle(net, [pmax, -100.0, pmax], steps=steps)
        imb, d2 = up.branches[1:]
        assert d2.pc[0] == -100.0 and d2.sw[0] == pytest.approx(imb.sw[-1], abs=1e-12)
        for p in (-100.0, -50.0, 0.0):
            np.testing.assert_array_equal(wet(d2.state_at(p)), wet(imb.state_at(-100.0)))
        assert d2.sw[-1] < d2.sw[0] and np.all(np.diff(d2.sw) <= 1e-15)
        flat = tp.cycle(net, [pmax, -100.0, -50.0, -80.0], steps=steps).branches
        assert flat[2].sw[0] == flat[2].sw[-1] == pytest.approx(imb.sw[-1], abs=1e-12)
        np.testing.assert_array_equal(wet(flat[2].state_at(-50.0)), wet(imb.state_at(-100.0)))
        np.testing.assert_array_equal(wet(flat[3].state_at(-80.0)), wet(imb.state_at(-100.0)))
    kr = tp.relative_permeability(net, up)  # its points on the drainage from below 0 too
    assert np.all(np.isfinite(kr.sw))
