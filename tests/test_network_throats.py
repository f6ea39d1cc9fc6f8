"""SPEC 4.1 and 4.3 on whole networks: throat sections built from the
triangulation, MS-P entry pressures of the lattice windows, the CLI."""

import numpy as np
import pytest

import tetrapore as tp
from packings import random_packing
from tetrapore.cli import main


@pytest.fixture(scope="module")
def fcc_net():
    return tp.PoreNetwork.from_packing(tp.fcc_packing(2, radius=1.0))


def _touching_triples(net, radius):
    c, tv = net.packing.centres, net.throat_vertices
    real = np.all(tv >= 0, axis=1)
    e = np.linalg.norm(c[tv[:, [0, 0, 1]]] - c[tv[:, [1, 2, 2]]], axis=2)
    return real & np.all(np.isclose(e, 2 * radius, rtol=1e-12), axis=1)


@pytest.mark.parametrize(("theta_deg", "expected"), [(0, 11.3198), (20, 10.8975), (40, 9.4645)])
def test_fcc_equilateral_windows(fcc_net, theta_deg, expected):
    touching = _touching_triples(fcc_net, 1.0)
    assert touching.sum() > 100
    pe = fcc_net.entry_pressure(sigma=1.0, theta=theta_deg, degrees=True)[touching]
    np.testing.assert_allclose(pe, expected, rtol=1e-5)
    # Void area of the equilateral window: triangle minus half a circle.
    area = fcc_net.throat_area[touching]
    np.testing.assert_allclose(area, np.sqrt(3) - np.pi / 2, rtol=1e-12)


def test_fcc_wall_windows(fcc_net):
    # Facets of two touching spheres resting on a wall: Pe R / sigma = 6.970.
    tv = fcc_net.throat_vertices
    c = fcc_net.packing.centres
    one_wall = (tv < 0).sum(axis=1) == 1
    pairs = np.sort(np.where(tv < 0, -1, tv), axis=1)[:, 1:]  # the two spheres
    gap = np.linalg.norm(c[pairs[:, 0]] - c[pairs[:, 1]], axis=1)
    resting = one_wall & np.isclose(gap, 2.0)
    assert resting.sum() > 20
    np.testing.assert_allclose(fcc_net.entry_pressure(1.0)[resting], 6.970, rtol=1e-4)


def test_entry_radius_bounds_on_random_packings():
    net = tp.PoreNetwork.from_packing(random_packing(400, np.random.default_rng(5), overlap=1.05))
    r, r_in = net.throat_entry_radius, net.throat_inscribed_radius
    assert np.all(r > 0) and np.all(np.isfinite(r))
    assert np.all(r <= r_in * (1 + 1e-12))
    # Larger contact angles make every throat easier to enter (SPEC 4.3).
    assert np.all(net.entry_radius(np.radians(30)) >= r * (1 - 1e-12))
    # Every pore has at least one throat; throats join distinct pores.
    assert np.all(net.throat_pores[:, 0] < net.throat_pores[:, 1])
    assert len(np.unique(net.throat_pores)) == net.n_pores


def test_walls_are_vertices_and_flags(fcc_net):
    v = fcc_net.pore_vertices
    for name, code in tp.network.WALLS.items():
        np.testing.assert_array_equal(fcc_net.touches(name), np.any(v == code, axis=1))
    assert fcc_net.touches("zmax").any() and fcc_net.touches("zmin").any()
    # Dbar of P*, the mass-weighted mean diameter: 2R for equal spheres.
    assert fcc_net.mean_diameter == pytest.approx(2.0, rel=1e-15)
    with pytest.raises(ValueError, match="unknown wall"):
        fcc_net.touches("top")


def test_theta_out_of_range(fcc_net):
    for bad in (-1, 90, 120, float("nan")):
        with pytest.raises(ValueError, match=r"\[0, 90\) degrees"):
            fcc_net.entry_pressure(theta=bad, degrees=True)
    with pytest.raises(ValueError, match="sigma"):
        fcc_net.entry_pressure(sigma=0)


def test_save_load_round_trip(tmp_path, fcc_net):
    back = tp.PoreNetwork.load(fcc_net.save(tmp_path / "net.npz"))
    for name in ("pore_vertices", "throat_pores", "pore_void_volume", "throat_entry_radius"):
        np.testing.assert_array_equal(getattr(back, name), getattr(fcc_net, name))


def test_cli_network(tmp_path, capsys):
    path = tp.fcc_packing(2, radius=0.5e-3).save(tmp_path / "fcc.txt")
    assert main(["network", str(path), "--out", str(tmp_path / "n.npz")]) == 0
    out = capsys.readouterr().out
    assert "pores" in out and "P*" in out and "hidden" in out
    with np.load(tmp_path / "n.npz") as z:
        assert z["throat_pores"].shape[1] == 2
    bad = tmp_path / "bad.txt"
    bad.write_text("1 2 3\n")
    assert main(["network", str(bad)]) == 1
    assert "needs 4 numbers" in capsys.readouterr().err


def test_chunked_geometry_is_identical_and_shows_progress(monkeypatch, capsys):
    from tetrapore.network import network as network_module

    packing = random_packing(300, np.random.default_rng(8), overlap=1.03)
    whole = tp.PoreNetwork.from_packing(packing, progress=False)
    monkeypatch.setattr(network_module._Stages, "CHUNK", 97)  # many small chunks
    chunked = tp.PoreNetwork.from_packing(packing, progress=True)
    for name in network_module._ARRAYS:
        np.testing.assert_array_equal(getattr(whole, name), getattr(chunked, name))
    err = capsys.readouterr().err
    assert "triangulating 300 spheres" in err and "throats" in err


def test_drained_edges_are_the_sphere_pairs_of_the_drained_cells():
    # Against a literal listing: every pair of sphere vertices of every cell,
    # each pair once with the set of its cells; then only the pairs within a
    # gap all of whose cells are flagged.
    from tetrapore import _core

    packing = tp.generate_packing("culligan2004", 0.45, n=200, seed=3, progress=False)
    net = tp.PoreNetwork.from_packing(packing)
    cells, c, r = net.pore_vertices, packing.centres, packing.radii
    every = {}
    for k, row in enumerate(cells.tolist()):
        for i in range(4):
            for j in range(i + 1, 4):
                a, b = row[i], row[j]
                if a >= 0 and b >= 0:
                    every.setdefault((min(a, b), max(a, b)), []).append(k)
    gap = {e: np.linalg.norm(c[e[1]] - c[e[0]]) - r[e[0]] - r[e[1]] for e in every}
    flag = np.random.default_rng(2).random(len(cells)) < 0.8
    max_gap = float(np.median(list(gap.values())))
    for drained, within in ((np.ones(len(cells), bool), np.inf), (flag, max_gap)):
        expect = {
            e: pores
            for e, pores in every.items()
            if gap[e] < within and drained[pores].all()
        }
        assert 0 < len(expect) <= len(every)
        # One range of lower spheres a thread: any count gives the same list.
        for threads in (1, 2, 3):
            flags = drained.astype(np.uint8)
            pairs, pore, start = _core.drained_edges(cells, c, r, flags, within, threads)
            assert [tuple(p) for p in pairs.tolist()] == sorted(expect)
            assert start[0] == 0 and start[-1] == len(pore) and np.all(np.diff(start) > 0)
            for k, key in enumerate(map(tuple, pairs.tolist())):
                assert pore[start[k] : start[k + 1]].tolist() == expect[key]
    # Walls only, or no cells: no edges.
    walls = np.array([[-1, -2, -3, 0]], dtype=np.int64)
    e = _core.drained_edges(walls, np.zeros((1, 3)), np.ones(1), np.ones(1, np.uint8), np.inf)
    assert e[0].shape == (0, 2) and e[2].tolist() == [0]
