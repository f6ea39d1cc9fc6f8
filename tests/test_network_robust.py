"""Every valid packing builds a network (SPEC 2, 4), with defined and checked throat values.

Wide size ratios, head space under the top wall, sections whose void is in parts; the
largest empty circle against brute force; thresholds set by one gap bitwise equal; exact
sphere-wall tangencies and void <= region to round-off.
"""

import numpy as np
import pytest

import tetrapore as tp
from largest_empty_circle import largest_empty_circle
from tetrapore import _core

SIDE = 3e-3  # m


def bidisperse(ratio, seed, n_big=20, n_small=200):
    """Random non-overlapping spheres, 20 big (0.36 mm) and 200 small (0.36 mm / ratio)."""
    rng = np.random.default_rng(seed)
    big = 0.12 * SIDE
    c, r = np.zeros((0, 3)), np.zeros(0)
    for rad, n in ((big, n_big), (big / ratio, n_small)):
        placed = 0
        while placed < n:
            p = rng.uniform(rad, SIDE - rad, 3)
            if np.all(np.linalg.norm(c - p, axis=1) > r + rad):
                c, r = np.vstack([c, p]), np.append(r, rad)
                placed += 1
    return tp.Packing(c, r, [[0.0, 0.0, 0.0], [SIDE] * 3])


def check_network(packing):
    """Build, then the laws: tiling, void closure, void <= region, Pe defined."""
    net = tp.PoreNetwork.from_packing(packing)
    box = packing.box_volume
    assert abs(net.pore_region_volume.sum() / box - 1) < 1e-9
    void = box - packing.solid_volume
    assert abs(net.pore_void_volume.sum() - void) < 1e-9 * box
    assert np.all(net.pore_void_volume <= net.pore_region_volume)
    assert np.all(net.pore_void_volume >= 0)
    r, r_in, area = net.throat_entry_radius, net.throat_inscribed_radius, net.throat_area
    assert np.all(np.isfinite(r)) and np.all(np.isfinite(r_in))
    assert np.all(r <= r_in * (1 + 1e-12))
    # Pe is finite, or infinite for the one stated reason: the section has no void.
    for theta in (0.0, 0.7):
        pe = net.entry_pressure(theta=theta)
        assert np.all(np.isfinite(pe) | (area <= 1e-13 * np.max(area)))
        assert np.all(net.entry_radius(theta) <= r_in * (1 + 1e-12))
    return net


@pytest.mark.parametrize("ratio", [2, 5, 10, 20, 100])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_wide_size_ratios_build(ratio, seed):
    check_network(bidisperse(ratio, seed))


@pytest.fixture(scope="module", params=[3, 4])
def dem(request):
    return tp.generate_packing("culligan2004", 0.44, n=300, seed=request.param, progress=False)


@pytest.mark.parametrize("head", [1.0, 1.5, 2.0, 3.0])
def test_head_space_under_the_top_wall_builds(dem, head):
    box = np.array(dem.box)
    box[1, 2] = box[0, 2] + head * (box[1, 2] - box[0, 2])
    check_network(tp.Packing(dem.centres, dem.radii, box))


# ---- sections: the largest empty circle against brute force -----------------------------


def rows(centres, radii, walls=()):
    """(3, 6) kernel row: circles then wall lines (point, inward unit normal), metres."""
    s = np.zeros((3, 6))
    k = len(radii)
    s[:k, 1:3] = centres
    s[:k, 3] = radii
    for w, (p, n) in enumerate(walls):
        s[k + w] = [1.0, p[0], p[1], 0.0, n[0], n[1]]
    return s


def random_sections(rng, n):
    """Three circles with radii over two decades and gaps from overlap to wide."""
    out = []
    while len(out) < n:
        r = 10 ** rng.uniform(-2, 0, 3)
        c = rng.uniform(-2, 2, (3, 2))
        d = np.linalg.norm(c[:, None] - c[None], axis=2) + np.eye(3) * 1e9
        if np.all(d > np.maximum(r[:, None], r[None]) * 1.01):
            e, f = c[1] - c[0], c[2] - c[0]
            if abs(e[0] * f[1] - e[1] * f[0]) > 1e-3:
                out.append(rows(c, r))
    return np.array(out)


PATHOLOGICAL = {
    # a 170 degree facet whose middle circle covers the opposite edge: void in two parts
    "middle circle across the edge": rows([[0, 0], [10, 0], [5, 0.5]], [1, 1, 2]),
    # small, small, big with the two small ones far apart: no circle touches all three
    "small small big": rows([[0, 0], [1, 0], [0.5, 0.6]], [0.01, 0.01, 0.5]),
    # the circle tangent to the three solids exists but lies outside the polygon
    "tangent circle outside": rows([[0, 0], [4, 0], [2, 0.9]], [0.5, 0.5, 0.5]),
    "circle far from a wall": rows([[0, 1], [0.1, 3]], [0.05, 0.05], [((0, 0), (0, 1))]),
    "one circle in a corner": rows([[2.0, 0.5]], [0.1], [((0, 0), (1, 0)), ((0, 0), (0, 1))]),
    "wide ratio on a wall": rows([[0, 1.0], [1.5, 0.02]], [1.0, 0.01], [((0, 0), (0, 1))]),
    # a band of constant width (edge parallel to the wall): the circle sits on a ridge
    "equal heights on a wall": rows([[0, 1], [10, 1]], [1.0, 1.0], [((0, 0), (0, 1))]),
    "long corner rectangle": rows([[3.0, 1.0]], [0.3], [((0, 0), (1, 0)), ((0, 0), (0, 1))]),
}


@pytest.mark.parametrize("name", sorted(PATHOLOGICAL))
def test_pathological_sections_get_the_largest_empty_circle(name):
    sec = PATHOLOGICAL[name]
    for scale in (1.0, 1e-4):
        out = _core.entry_radii(sec[None] * [1, scale, scale, scale, 1, 1], np.zeros(1), 1, True)
        lec = largest_empty_circle(sec) * scale
        assert abs(out["r_inscribed"][0] - lec) <= 1e-9 * lec
        assert 0 < out["r_entry"][0] <= out["r_inscribed"][0]


def dense_sections(rng, n):
    """Three circles with pair distances (Ri + Rj)(1 + eps), eps in [-0.05, 0.3]."""
    r = rng.uniform(0.3, 1.5, (n, 3))
    eps = rng.uniform(-0.05, 0.3, (n, 3))
    d01, d12, d20 = ((r[:, k] + r[:, (k + 1) % 3]) * (1 + eps[:, k]) for k in range(3))
    x2 = (d01**2 + d20**2 - d12**2) / (2 * d01)
    c = np.zeros((n, 3, 2))
    c[:, 1, 0], c[:, 2, 0], c[:, 2, 1] = d01, x2, np.sqrt(np.maximum(d20**2 - x2**2, 0))
    return np.array([rows(c[k], r[k]) for k in range(n) if c[k, 2, 1] > 1e-3])


def test_random_sections_get_the_largest_empty_circle():
    rng = np.random.default_rng(7)
    sec = np.concatenate([random_sections(rng, 40), dense_sections(rng, 40)])
    out = _core.entry_radii(sec, np.zeros(len(sec)), 1, True)
    for k in range(len(sec)):
        lec = largest_empty_circle(sec[k])
        assert abs(out["r_inscribed"][k] - lec) <= 1e-9 * max(lec, 1e-12), k
    st = out["status"]
    assert np.all(out["r_entry"][st != 4] > 0)
    assert np.all(out["r_entry"] <= out["r_inscribed"])
    assert {0, 1, 3, 5} <= set(st)


def test_pressure_continuous_where_the_void_splits():
    # A void splits only across a gap too wide for the largest empty circle: the section
    # next to the split is status 3 with r_c = r_inscribed, which status 5 continues.
    rng = np.random.default_rng(3)
    sec = np.concatenate([random_sections(rng, 3000), dense_sections(rng, 20000)])
    for theta in (0.0, 0.6):
        out = _core.entry_radii(sec, np.full(len(sec), theta), 1, True)
        five = out["status"] == 5
        assert five.sum() > 100
        assert np.all(out["r_min"][five] >= out["r_inscribed"][five])


def test_void_in_parts_is_entered_through_the_easiest_part():
    sec = PATHOLOGICAL["middle circle across the edge"]
    out = _core.entry_radii(sec[None], np.zeros(1), 1, True)
    assert out["status"][0] == 5
    assert out["r_entry"][0] == out["r_inscribed"][0]
    assert np.isnan(out["area_nw"][0])
    # The void area is the sum of the parts: polygon minus the discs by Monte Carlo.
    rng = np.random.default_rng(1)
    pts = rng.uniform([0, 0], [10, 0.5], (400_000, 2))
    tri = sec[:, 1:3]
    inside = np.ones(len(pts), bool)
    for k in range(3):
        a, b = tri[k], tri[(k + 1) % 3]
        inside &= (b[0] - a[0]) * (pts[:, 1] - a[1]) - (b[1] - a[1]) * (pts[:, 0] - a[0]) > 0
    for c, r in zip(tri, sec[:, 3], strict=True):
        inside &= np.sum((pts - c) ** 2, axis=1) > r * r
    p = inside.mean()
    mc, err = p * 5.0, np.sqrt(p * (1 - p) / len(pts)) * 5.0
    assert abs(out["void_area"][0] - mc) < 5 * err
    # Theta changes nothing in a split section: each part is entered at its largest circle.
    out40 = _core.entry_radii(sec[None], np.radians([40.0]), 1, True)
    assert out40["r_entry"][0] == out["r_entry"][0]


# ---- thresholds set by one gap are bitwise equal --------------------------------------------


def gap_clamped(net):
    """{throat: pair} for throats whose r_entry is one pair's gap radius (theta = 0): half
    the clearance of two spheres, or of a sphere and a wall (pair (sphere, wall code))."""
    v = net.throat_vertices
    c, r, box = net.packing.centres, net.packing.radii, np.asarray(net.packing.box)
    out = {}
    for t in range(len(v)):
        spheres = [int(x) for x in v[t] if x >= 0]
        walls = [int(x) for x in v[t] if x < 0]
        pairs = [(a, b) for k, a in enumerate(spheres) for b in spheres[k + 1 :]]
        pairs += [(a, w) for a in spheres for w in walls]
        for a, b in pairs:
            if b >= 0:
                a, b = min(a, b), max(a, b)
                half = 0.5 * (np.linalg.norm(c[a] - c[b]) - r[a] - r[b])
            else:
                axis, side = (-b - 1) // 2, (-b - 1) % 2
                depth = c[a, axis] - box[0, axis] if side == 0 else box[1, axis] - c[a, axis]
                half = 0.5 * (depth - r[a])
            if half > 0 and abs(net.throat_entry_radius[t] - half) <= 1e-9 * half:
                out[t] = (a, b)
    return out


def test_throats_clamped_to_one_gap_are_bitwise_equal(dem):
    net = tp.PoreNetwork.from_packing(dem)
    clamped = gap_clamped(net)
    by_pair = {}
    for t, pair in clamped.items():
        by_pair.setdefault(pair, set()).add(net.throat_entry_radius[t])
    shared = [p for p in by_pair if sum(1 for q in clamped.values() if q == p) > 1]
    assert len(shared) > 20 and any(p[1] < 0 for p in shared)  # sphere pairs and sphere-wall
    assert all(len(by_pair[p]) == 1 for p in shared)
    # The same bits after permuting the spheres and mirroring the packing (x -> -x).
    rng = np.random.default_rng(0)
    perm = rng.permutation(len(dem.radii))
    box = np.array(dem.box)
    box[:, 0] = -box[::-1, 0]
    mirrored = tp.Packing(dem.centres[perm] * [-1, 1, 1], dem.radii[perm], box)
    other = tp.PoreNetwork.from_packing(mirrored)
    # Mirroring x exchanges the walls xmin (-1) and xmax (-2).
    relabel = {-1: -2, -2: -1}

    def name(v):
        return tuple(sorted(int(perm[x]) if x >= 0 else relabel.get(int(x), int(x)) for x in v))

    key = {name(v): t for t, v in enumerate(other.throat_vertices)}
    for t, pair in clamped.items():
        u = key[tuple(sorted(int(x) for x in net.throat_vertices[t]))]
        assert other.throat_entry_radius[u] == net.throat_entry_radius[t], pair


# ---- pore volumes: tangencies and slivers ----------------------------------------------------


@pytest.mark.parametrize("builder", [tp.fcc_packing, tp.simple_cubic_packing])
def test_spheres_tangent_to_the_walls_closed_forms(builder):
    R = 0.4e-3
    net = tp.PoreNetwork.from_packing(builder(3, radius=R))
    corner = (net.pore_vertices < 0).sum(axis=1) == 3
    assert corner.sum() == 8
    # Corner pore: the cube of side R between a centre and the box corner, one ball octant.
    np.testing.assert_allclose(net.pore_region_volume[corner], R**3, rtol=1e-12)
    want = R**3 * (1 - np.pi / 6)
    assert np.all(np.abs(net.pore_void_volume[corner] - want) <= 1e-12 * want)
    mean = net.pore_void_volume.mean()
    solid = net.packing.solid_volume
    assert abs(net.pore_void_volume.sum() - (net.packing.box_volume - solid)) <= 1e-12 * mean


@pytest.mark.parametrize("builder", [tp.fcc_packing, tp.simple_cubic_packing])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_void_never_exceeds_region_on_jittered_lattices(builder, seed):
    # Lattice sites jittered by 1e-9 of the radius, radii 1e-9 too large: slivers and
    # spheres all but tangent to the walls and to the faces of their regions.
    rng = np.random.default_rng(seed)
    base = builder(3, radius=1e-3)
    c = base.centres + rng.normal(0, 1e-12, base.centres.shape)
    packing = tp.Packing(c, base.radii * (1 + 1e-9), base.box)
    net = tp.PoreNetwork.from_packing(packing)
    assert np.all(net.pore_void_volume <= net.pore_region_volume)
    mean = net.pore_void_volume.mean()
    void = packing.box_volume - packing.solid_volume
    assert abs(net.pore_void_volume.sum() - void) <= 1e-12 * mean
