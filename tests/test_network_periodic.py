"""Periodic packings and their networks: ghost copies, canonical pores, invariance."""

import numpy as np
import pytest

import tetrapore as tp
from packings import jittered_fcc, periodic_packing
from tetrapore.packing import PackingError


@pytest.fixture(scope="module", params=["xyz", "xy", "x"])
def periodic_net(request):
    p = periodic_packing(400, np.random.default_rng(7), request.param)
    return tp.PoreNetwork.from_packing(p)


def test_regions_tile_the_periodic_box(periodic_net):
    p = periodic_net.packing
    volume = p.box_volume
    assert abs(periodic_net.pore_region_volume.sum() - volume) <= 1e-9 * volume
    # No overlaps (contacts at most): the solid volume is exact.
    assert len(p.overlapping_pairs) == 0
    void = volume - p.solid_volume
    assert abs(periodic_net.pore_void_volume.sum() - void) <= 1e-9 * volume


def test_throat_lengths_are_the_norms_of_the_throat_ends(periodic_net):
    """The compiled lengths are NumPy's norm of the two ends, the second at its copy
    that meets the first, bit for bit (the flow's L of the centroid rule)."""
    from tetrapore.flow import throat_lengths

    near, far = periodic_net.throat_ends(periodic_net.pore_centroid)
    expected = np.linalg.norm(near - far, axis=1)
    for threads in (1, 2):
        length = throat_lengths(periodic_net, "centroid", threads=threads)
        np.testing.assert_array_equal(length, expected)
    # Without the shift the lengths of the throats across the faces would be a period long.
    assert expected.max() < 0.5 * np.min(periodic_net.box[1] - periodic_net.box[0])


def test_fully_periodic_pores_have_four_neighbours():
    net = tp.PoreNetwork.from_packing(periodic_packing(300, np.random.default_rng(3), True))
    assert (net.pore_neighbours >= 0).all()
    assert not net.pore_walls.any()
    assert (np.bincount(net.throat_pores.ravel(), minlength=net.n_pores) == 4).all()
    # Each throat's facet is held by both its pores: the second pore's copy,
    # shifted by throat_shift, has the facet's three spheres at the same places.
    sphere, centre = net.vertex_sphere, net.vertex_centres
    length = net.box[1] - net.box[0]
    for t in range(0, net.n_throats, 97):
        a, b = net.throat_pores[t]
        facet = centre[net.throat_vertices[t]]
        copy = centre[net.pore_vertices[b]] + net.throat_shift[t] * length
        matched = [np.isclose(copy, x, rtol=0, atol=1e-12).all(axis=1).any() for x in facet]
        assert all(matched)
        assert set(sphere[net.throat_vertices[t]]) <= set(sphere[net.pore_vertices[a]])


def _wrapped(packing, shift):
    length = packing.box[1] - packing.box[0]
    moved = packing.centres + np.where(packing.periodic, shift, 0.0)
    moved = packing.box[0] + np.mod(moved - packing.box[0], length)
    return tp.Packing(moved, packing.radii, packing.box, periodic=packing.periodic)


def _mirrored(packing):
    """x -> -x about the box's middle (a mirror image of the same medium)."""
    c = packing.centres.copy()
    c[:, 0] = packing.box[0, 0] + packing.box[1, 0] - c[:, 0]
    c[:, 0] = np.where(c[:, 0] >= packing.box[1, 0], packing.box[0, 0], c[:, 0])
    return tp.Packing(c, packing.radii, packing.box, periodic=packing.periodic)


@pytest.mark.parametrize("periodic", ["xy", "xyz"])
@pytest.mark.parametrize("change", ["translated", "mirrored"])
def test_the_same_medium_moved_across_the_periodic_faces(periodic, change):
    p = periodic_packing(500, np.random.default_rng(11), periodic)
    q = _wrapped(p, np.array([0.377, 0.613, 0.291])) if change == "translated" else _mirrored(p)
    a, b = tp.PoreNetwork.from_packing(p), tp.PoreNetwork.from_packing(q)
    assert a.n_pores == b.n_pores and a.n_throats == b.n_throats
    # The packing has touching pairs: a section's area at a tangency is known to
    # the square root of the round-off only (about 1e-8), which moving changes.
    tolerance = {"throat_area": 1e-7}
    for name in ("pore_region_volume", "pore_void_volume", "throat_area", "throat_entry_radius"):
        x, y = np.sort(getattr(a, name)), np.sort(getattr(b, name))
        rtol = tolerance.get(name, 1e-9)
        np.testing.assert_allclose(x, y, rtol=rtol, atol=1e-12 * x.max(), err_msg=name)
    if periodic == "xy":
        da, db = tp.drainage(a), tp.drainage(b)
        np.testing.assert_allclose(da.pc, db.pc, rtol=1e-9)
        np.testing.assert_allclose(da.sw, db.sw, rtol=1e-9, atol=1e-12)
        assert da.residual_sw == pytest.approx(db.residual_sw, rel=1e-9)


def test_sphere_order_does_not_matter():
    p = periodic_packing(400, np.random.default_rng(5), "xy")
    perm = np.random.default_rng(0).permutation(p.n)
    q = tp.Packing(p.centres[perm], p.radii[perm], p.box, periodic="xy")
    a, b = tp.PoreNetwork.from_packing(p), tp.PoreNetwork.from_packing(q)
    np.testing.assert_allclose(
        np.sort(a.throat_entry_radius), np.sort(b.throat_entry_radius), rtol=1e-12
    )
    assert tp.drainage(a).residual_sw == pytest.approx(tp.drainage(b).residual_sw, rel=1e-12)


def _p_star(net, r):
    """Pe R / sigma of the throats between spheres only (no wall vertex)."""
    walled = (net.throat_vertices < 0).any(axis=1)
    return net.entry_pressure(1.0)[~walled] * r


@pytest.mark.parametrize("r", [1e-3, 0.37])
@pytest.mark.parametrize("lattice", ["simple cubic", "fcc"])
def test_periodic_lattice_throats_are_the_bulk_ones(lattice, r):
    # Degenerate cells everywhere: every copy must split them as its original.
    if lattice == "simple cubic":
        n = 4
        walled = tp.simple_cubic_packing(5, r)
        i = np.stack(np.meshgrid(*[np.arange(n)] * 3, indexing="ij"), -1).reshape(-1, 3)
        centres, side = 2 * r * i + r, 2 * r * n
    else:
        half, n = np.sqrt(2.0) * r, 3
        walled = tp.fcc_packing(3, r)
        i = np.stack(np.meshgrid(*[np.arange(2 * n)] * 3, indexing="ij"), -1).reshape(-1, 3)
        i = i[i.sum(axis=1) % 2 == 0]
        centres, side = half * i + 0.5 * half, 2 * n * half
    p = tp.Packing(centres, np.full(len(centres), r), [[0, 0, 0], [side] * 3], periodic=True)
    net = tp.PoreNetwork.from_packing(p)
    assert abs(net.pore_region_volume.sum() - p.box_volume) <= 1e-9 * p.box_volume
    porosity = 1 - np.pi / 6 if lattice == "simple cubic" else 1 - np.pi / np.sqrt(18)
    assert net.porosity == pytest.approx(porosity, rel=1e-9)
    # Every throat is one of the lattice's bulk throats, and every bulk kind is
    # there (SPEC 4.3: 11.3198 for the triangle of three touching spheres).
    bulk = np.unique(np.round(_p_star(tp.PoreNetwork.from_packing(walled), r), 6))
    values = _p_star(net, r)
    gap = np.abs(values[:, None] - bulk[None, :]).min(axis=1)
    assert (gap <= 1e-6 * values).all()
    assert len(np.unique(np.round(values, 6))) == len(bulk)
    if lattice == "fcc":
        assert bulk.max() == pytest.approx(11.3198, abs=1e-4)


@pytest.mark.parametrize("periodic", ["xyz", "xy"])
def test_a_box_of_one_sphere(periodic):
    # A simple cubic lattice of period 1: its cells span whole periods, and a
    # cell meets two copies of another across two facets.
    p = tp.Packing([[0.5, 0.5, 0.5]], [0.1], [[0, 0, 0], [1, 1, 1]], periodic=periodic)
    net = tp.PoreNetwork.from_packing(p)
    assert abs(net.pore_region_volume.sum() - 1.0) <= 1e-12
    assert net.porosity == pytest.approx(1 - 4 / 3 * np.pi * 0.1**3, rel=1e-12)
    assert (np.bincount(net.throat_pores.ravel(), minlength=net.n_pores) == 4).all()


def test_save_and_load_keep_the_periodic_network(tmp_path):
    net = tp.PoreNetwork.from_packing(periodic_packing(200, np.random.default_rng(2), "xy"))
    back = tp.PoreNetwork.load(net.save(tmp_path / "p.npz"))
    assert back.periodic == (True, True, False)
    for name in ("pore_vertices", "vertex_sphere", "vertex_image", "throat_shift"):
        np.testing.assert_array_equal(getattr(back, name), getattr(net, name))
    np.testing.assert_array_equal(back.vertex_centres, net.vertex_centres)
    np.testing.assert_array_equal(tp.drainage(back).sw, tp.drainage(net).sw)


def test_periodic_packing_checks():
    box = [[0, 0, 0], [1, 1, 1]]
    # Crossing a periodic face is allowed; the walled axes are still checked.
    tp.Packing([[0.02, 0.5, 0.5]], [0.1], box, periodic="x")
    with pytest.raises(PackingError, match="cross a wall"):
        tp.Packing([[0.5, 0.5, 0.02]], [0.1], box, periodic="x")
    with pytest.raises(PackingError, match="shorter than four largest diameters"):
        tp.Packing([[0.5, 0.5, 0.5]], [0.2], box, periodic="xy")
    # Two spheres whose centres are close only across the periodic face.
    with pytest.raises(PackingError, match=r"\(0, 1\)"):
        tp.Packing([[0.01, 0.5, 0.5], [0.97, 0.5, 0.5]], [0.1, 0.1], box, periodic="x")
    with pytest.raises(PackingError, match="periodic must be"):
        tp.Packing([[0.5, 0.5, 0.5]], [0.1], box, periodic="xw")


def test_periodic_overlaps_and_solid_volume():
    box = [[0, 0, 0], [1, 1, 1]]
    p = tp.Packing([[0.05, 0.5, 0.5], [0.9, 0.5, 0.5]], [0.1, 0.1], box, periodic=True)
    np.testing.assert_array_equal(p.overlapping_pairs, [[0, 1]])
    d = 0.15  # across the face
    lens = np.pi * (0.2 - d) ** 2 * (d**2 + 4 * d * 0.1) / (12 * d)
    assert p.solid_volume == pytest.approx(2 * 4 / 3 * np.pi * 0.1**3 - lens, rel=1e-12)


def test_periodic_files(tmp_path):
    p = periodic_packing(300, np.random.default_rng(1), "xy")
    back = tp.read_packing(p.save(tmp_path / "p.txt"))
    assert back.periodic == (True, True, False)
    np.testing.assert_array_equal(back.centres, p.centres)
    # A periodic YADE SpherePack: the cell [0, L], centres unwrapped.
    (tmp_path / "y.txt").write_text("##PERIODIC:: 4 4 4\n-0.5 1 1 0.4 -1\n2 2 5 0.4 -1\n")
    y = tp.read_packing(tmp_path / "y.txt")
    assert y.periodic == (True, True, True)
    np.testing.assert_allclose(y.centres, [[3.5, 1, 1], [2, 2, 1]])


def test_what_needs_walls_says_so():
    net = tp.PoreNetwork.from_packing(periodic_packing(200, np.random.default_rng(4), "xy"))
    with pytest.raises(ValueError, match="periodic along x"):
        tp.drainage(net, axis="x")
    with pytest.raises(ValueError, match="periodic along y"):
        tp.permeability(net, axis="y")
    with pytest.raises(ValueError, match="not available for periodic packings"):
        tp.coupled_drainage(net.packing, pc_steps=2)


@pytest.fixture(scope="module")
def dense_xy():
    """A dense jittered-lattice packing periodic along x and y (walls on z)."""
    return jittered_fcc("xy", cells=6, jitter=0.07, radii=(0.3, 0.35))


def test_periodic_permeability_is_invariant_and_conserves_mass(dense_xy):
    net = tp.PoreNetwork.from_packing(dense_xy)
    res = tp.permeability(net, axis="z")
    # Every throat joins its pores' nearest copies: no length near a period.
    lengths = res.conductances.length
    assert lengths.max() < 4 * dense_xy.radii.max()
    # Mass balance in every free pore, to 1e-10 of the total flux.
    net_in = np.zeros(net.n_pores)
    np.add.at(net_in, net.throat_pores[:, 0], -res.throat_flux)
    np.add.at(net_in, net.throat_pores[:, 1], res.throat_flux)
    free = ~(res.inlet | res.outlet)
    assert np.abs(net_in[free]).max() <= 1e-10 * res.flow_rate
    # Translated across the periodic faces, and x and y swapped: the same k.
    length = dense_xy.box[1] - dense_xy.box[0]
    moved = dense_xy.centres + np.array([0.37e-3, 2.21e-3, 0.0])
    moved[:, :2] = np.mod(moved[:, :2], length[:2])
    for centres in (moved, dense_xy.centres[:, [1, 0, 2]]):
        other = tp.Packing(centres, dense_xy.radii, dense_xy.box, periodic="xy")
        k = tp.permeability(tp.PoreNetwork.from_packing(other), axis="z").k
        assert k == pytest.approx(res.k, rel=1e-9)


def test_periodic_relative_permeability(dense_xy):
    net = tp.PoreNetwork.from_packing(dense_xy)
    kr = tp.relative_permeability(net, tp.drainage(net), max_points=4)
    assert kr.kr_w[0] == pytest.approx(1.0, rel=1e-9)
    assert (kr.kr_w + kr.kr_nw <= 1 + 1e-9).all()


def test_pictures_of_a_periodic_network(tmp_path):
    import meshio

    net = tp.PoreNetwork.from_packing(periodic_packing(300, np.random.default_rng(6), "xy"))
    result = tp.drainage(net)
    files = result.to_vtk(tmp_path / "p")
    mesh = meshio.read(files["pores"])
    # The regions drawn tile the box: their volumes are the pores'.
    total = 0.0
    for block in mesh.cells:
        if block.type == "tetra":
            v = mesh.points[block.data]
            total += np.abs(np.einsum("ij,ij->i", np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]),
                                      v[:, 3] - v[:, 0])).sum() / 6
    tetra = (net.pore_vertices >= 0).all(axis=1)
    assert total == pytest.approx(net.pore_region_volume[tetra].sum(), rel=1e-9)
    import matplotlib

    matplotlib.use("Agg")
    result.plot_phase_slices([float(result.pc[-1])])
