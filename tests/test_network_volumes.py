"""SPEC 4.2: pore regions tile the box, void volumes add up to box minus solid,
and each pore's void volume matches an independent Monte Carlo estimate."""

import numpy as np
import pytest

import tetrapore as tp
from packings import random_packing
from tetrapore.packing.packing import lens_volume


def closure(packing):
    net = tp.PoreNetwork.from_packing(packing)
    box = packing.box_volume
    # Independent solid volume: whole spheres minus pair lenses (no wall crossings here).
    r = packing.radii
    solid = 4 / 3 * np.pi * np.sum(r**3)
    p = packing.overlapping_pairs
    if len(p):
        d = np.linalg.norm(packing.centres[p[:, 0]] - packing.centres[p[:, 1]], axis=1)
        solid -= lens_volume(r[p[:, 0]], r[p[:, 1]], d).sum()
    return (
        net,
        net.pore_region_volume.sum() / box - 1,
        (net.pore_void_volume.sum() - (box - solid)) / box,
    )


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("overlap", [1.0, 1.08])
def test_random_packings_tile_the_box(seed, overlap):
    packing = random_packing(300, np.random.default_rng(seed), overlap=overlap)
    if overlap > 1:
        assert len(packing.overlapping_pairs) > 20
    net, region_err, void_err = closure(packing)
    assert abs(region_err) < 1e-9
    assert abs(void_err) < 1e-9
    assert np.all(net.pore_void_volume >= 0) and np.all(net.pore_region_volume >= 0)


@pytest.mark.parametrize("builder", [tp.fcc_packing, tp.simple_cubic_packing])
def test_lattices_tile_the_box(builder):
    net, region_err, void_err = closure(builder(3, radius=0.4e-3))
    assert abs(region_err) < 1e-9 and abs(void_err) < 1e-9
    # Every pore of a lattice of touching spheres has void and region >= void.
    assert np.all(net.pore_region_volume >= net.pore_void_volume)


def test_fcc_interior_pores_are_the_lattice_holes():
    # Interior cells of FCC are the regular tetrahedral holes (edge 2R) and
    # quarters of the octahedral holes (one edge 2 sqrt(2) R); both have the
    # volume (2R)^3 / (6 sqrt(2)).
    R = 1.0
    net = tp.PoreNetwork.from_packing(tp.fcc_packing(2, radius=R))
    inner = np.all(net.pore_vertices >= 0, axis=1)
    c = net.packing.centres[net.pore_vertices[inner]]
    edges = np.linalg.norm(c[:, [0, 0, 0, 1, 1, 2]] - c[:, [1, 2, 3, 2, 3, 3]], axis=2)
    regular = np.all(np.isclose(edges, 2 * R), axis=1)
    quarter = np.isclose(edges, 2 * np.sqrt(2) * R).sum(axis=1) == 1
    assert np.all(regular | quarter) and regular.any() and quarter.any()
    tet = (2 * R) ** 3 / (6 * np.sqrt(2))
    assert np.allclose(net.pore_region_volume[inner], tet, rtol=1e-12)
    # Void of the regular tetrahedron: volume minus 4 sectors of the vertex
    # solid angle acos(23/27).
    void = net.pore_void_volume[inner]
    assert np.allclose(void[regular], tet - 4 * np.arccos(23 / 27) * R**3 / 3, rtol=1e-12)
    # Quarter octahedron: every vertex of the octahedral hole sees 4 asin(1/3);
    # the four quarters around the long diagonal give each of its two ends a
    # quarter of that and each of the two others a half.
    omega = 4 * np.arcsin(1 / 3)
    solid = (2 * omega / 4 + 2 * omega / 2) * R**3 / 3
    assert np.allclose(void[quarter], tet - solid, rtol=1e-12)


def test_flat_tetrahedra_whose_spheres_cross_the_opposite_face():
    # Four big spheres with almost coplanar centres: the flat cells' spheres
    # reach through their opposite faces (the sector formula would be wrong).
    c = (
        np.array(
            [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.0, 1.7, 0.0], [1.0, 0.6, 0.08], [1.0, 0.6, -1.9]]
        )
        + 3.0
    )
    r = np.array([0.98, 0.98, 0.98, 0.97, 0.9])
    packing = tp.Packing(c, r, [[0, 0, 0], [6, 6, 6]])
    net, region_err, void_err = closure(packing)
    assert abs(region_err) < 1e-9 and abs(void_err) < 1e-9
    inner = np.all(net.pore_vertices >= 0, axis=1)
    assert inner.any()
    assert np.all(net.pore_void_volume >= 0)


def _in_region(points, vertices, centres, box):
    """Independent membership test: the region is conv(real vertices) swept
    along the outward normals of its walls, clipped to the box."""
    real = [v for v in vertices if v >= 0]
    walls = [-v - 1 for v in vertices if v < 0]  # 2 * axis + side
    axes = [w // 2 for w in walls]
    pts = np.asarray(points)
    inside = np.all((pts >= box[0]) & (pts <= box[1]), axis=1)
    if not walls:
        a, b, c, d = centres[real]
        m = np.column_stack([b - a, c - a, d - a])
        lam = np.linalg.solve(m, (pts - a).T).T
        return inside & np.all(lam >= 0, axis=1) & (lam.sum(axis=1) <= 1)
    if len(walls) == 1:
        ax = axes[0]
        other = [k for k in range(3) if k != ax]
        tri = centres[real]
        a, b, c = tri[:, other]
        m = np.column_stack([b - a, c - a])
        lam = np.linalg.solve(m, (pts[:, other] - a).T).T
        in_tri = np.all(lam >= 0, axis=1) & (lam.sum(axis=1) <= 1)
        height = (
            tri[0, ax]
            + lam[:, 0] * (tri[1, ax] - tri[0, ax])
            + lam[:, 1] * (tri[2, ax] - tri[0, ax])
        )
        below = pts[:, ax] <= height if walls[0] % 2 == 0 else pts[:, ax] >= height
        return inside & in_tri & below
    if len(walls) == 2:
        g = 3 - axes[0] - axes[1]
        a, b = centres[real]
        u = (pts[:, g] - a[g]) / (b[g] - a[g])
        ok = (u >= 0) & (u <= 1)
        p = a + u[:, None] * (b - a)
        for w, ax in zip(walls, axes, strict=True):
            ok &= pts[:, ax] <= p[:, ax] if w % 2 == 0 else pts[:, ax] >= p[:, ax]
        return inside & ok
    (a,) = centres[real]
    ok = inside.copy()
    for w, ax in zip(walls, axes, strict=True):
        ok &= pts[:, ax] <= a[ax] if w % 2 == 0 else pts[:, ax] >= a[ax]
    return ok


def test_void_volume_of_pores_matches_monte_carlo():
    rng = np.random.default_rng(7)
    packing = random_packing(150, rng, overlap=1.06)
    net = tp.PoreNetwork.from_packing(packing)
    c, r, box = packing.centres, packing.radii, packing.box
    n_walls = (net.pore_vertices < 0).sum(axis=1)
    chosen = []
    for k in range(4):  # the largest pore with 0, 1, 2 and 3 walls
        ids = np.nonzero(n_walls == k)[0]
        chosen.append(ids[np.argmax(net.pore_region_volume[ids])])
    # and the flattest tetrahedron (least volume for its longest edge)
    inner = np.nonzero(n_walls == 0)[0]
    pts4 = c[net.pore_vertices[inner]]
    edge = np.linalg.norm(pts4[:, [0, 0, 0, 1, 1, 2]] - pts4[:, [1, 2, 3, 2, 3, 3]], axis=2).max(1)
    chosen.append(inner[np.argmin(net.pore_region_volume[inner] / edge**3)])
    for pore in chosen:
        verts = net.pore_vertices[pore]
        corners = np.vstack([c[v] if v >= 0 else np.full(3, np.nan) for v in verts])
        lo = np.where(np.isnan(corners), np.inf, corners).min(axis=0)
        hi = np.where(np.isnan(corners), -np.inf, corners).max(axis=0)
        for v in verts[verts < 0]:  # extend the sampling box to each wall
            ax, side = (-v - 1) // 2, (-v - 1) % 2
            if side == 0:
                lo[ax] = box[0][ax]
            else:
                hi[ax] = box[1][ax]
        n = 200_000
        pts = rng.uniform(lo, hi, (n, 3))
        vol = np.prod(hi - lo)
        inside = _in_region(pts, verts, c, box)
        reach = np.linalg.norm(hi - lo) + r.max()
        near = np.nonzero(np.linalg.norm(c - (lo + hi) / 2, axis=1) < reach)[0]
        solid = np.zeros(n, bool)
        for i in near:
            solid |= np.sum((pts - c[i]) ** 2, axis=1) < r[i] ** 2
        for estimate, exact in [
            (inside, net.pore_region_volume[pore]),
            (inside & ~solid, net.pore_void_volume[pore]),
        ]:
            f = estimate.mean()
            sd = vol * np.sqrt(f * (1 - f) / n)
            assert abs(vol * f - exact) < 4.5 * sd + 1e-12 * vol, (pore, verts, vol * f, exact, sd)


def test_same_result_on_one_and_two_threads():
    packing = random_packing(400, np.random.default_rng(3), overlap=1.05)
    a = tp.PoreNetwork.from_packing(packing, threads=1)
    b = tp.PoreNetwork.from_packing(packing, threads=2)
    for name in ("pore_void_volume", "pore_region_volume", "throat_entry_radius", "throat_area"):
        assert np.array_equal(getattr(a, name), getattr(b, name))


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_tiny_packings_work(n):
    c = np.array([[1, 1, 1], [2.2, 1, 1], [1.6, 2.1, 1], [1.6, 1.5, 2.1]])[:n] * 1e-3
    packing = tp.Packing(c, np.full(n, 0.5e-3), [[0, 0, 0], [3.2e-3, 3.2e-3, 3.2e-3]])
    net, region_err, void_err = closure(packing)
    assert net.n_pores > 0 and net.n_throats > 0
    assert abs(region_err) < 1e-9 and abs(void_err) < 1e-9


def test_spheres_crossing_the_walls():
    # Spheres allowed to cross a wall by up to 5 % of their radius: the exact
    # solid of the pore regions (clipped by the wall planes) must equal the
    # packing's solid volume (sphere minus cap beyond each wall, minus lenses).
    rng = np.random.default_rng(21)
    packing = random_packing(200, rng, overlap=1.05)
    c, r = packing.centres.copy(), packing.radii.copy()
    lo, hi = packing.box
    near = np.argsort(np.minimum(c - lo, hi - c).min(axis=1))[:25]
    for i in near:  # push each near-wall sphere so that it crosses its nearest wall by 4 %
        axis = np.argmin(np.minimum(c[i] - lo, hi - c[i]))
        low = c[i, axis] - lo[axis] < hi[axis] - c[i, axis]
        c[i, axis] = lo[axis] + 0.96 * r[i] if low else hi[axis] - 0.96 * r[i]
    crossing = tp.Packing(c, r, packing.box)
    net = tp.PoreNetwork.from_packing(crossing)
    box = crossing.box_volume
    assert abs(net.pore_region_volume.sum() / box - 1) < 1e-9
    solid_exact = box - net.pore_void_volume.sum()
    assert solid_exact == pytest.approx(crossing.solid_volume, rel=1e-9)
    assert crossing.solid_volume < 4 / 3 * np.pi * np.sum(r**3)  # the caps were cut off
