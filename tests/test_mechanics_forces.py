"""Capillary forces of displacement states (issue 11): balance, chi, a_nw, invariance."""

import numpy as np
import pytest

import tetrapore as tp
from tetrapore.displacement.phases import NON_WETTING_PHASES

SIGMA = 0.0728


@pytest.fixture(scope="module")
def packing():
    return tp.generate_packing("culligan2004", 0.45, n=300, seed=4, progress=False)


@pytest.fixture(scope="module")
def drained(packing):
    net = tp.PoreNetwork.from_packing(packing)
    return net, tp.drainage(net, sigma=SIGMA)


@pytest.fixture(scope="module")
def path(drained):
    return tp.capillary_path(*drained)


def test_saturated_state_has_chi_one_and_no_interface(drained):
    net, result = drained
    first = result.pc[1]  # the first drainage event: below it Sw = 1
    loads = tp.capillary_forces(net, result, 0.5 * first)
    assert loads.sw == 1.0
    assert loads.chi == pytest.approx(1.0, abs=1e-12)
    assert loads.effective_pressure == pytest.approx(0.0, abs=1e-12 * first)
    assert loads.a_nw["total"] == 0.0 and loads.interface_area["total"] == 0.0


def test_chi_between_zero_and_one_along_primary_drainage(path):
    rising = path.pc > 0
    assert rising.sum() > 50
    assert np.all(path.chi[rising] >= -1e-12) and np.all(path.chi[rising] <= 1 + 1e-12)
    assert np.isnan(path.chi[path.pc == 0]).all()  # no capillary pressure: undefined
    # Drained to the residual saturation, the grains see mostly the non-wetting pressure.
    assert path.chi[-1] < 0.5 < path.chi[rising][0]
    np.testing.assert_allclose(
        path.a_nw["total"], sum(path.a_nw[k] for k in tp.mechanics.INTERFACES)
    )
    assert path.a_nw["total"][0] == 0.0 and np.all(path.a_nw["total"][1:] > 0)


def test_forces_on_grains_and_walls_sum_to_zero(drained):
    net, result = drained
    for pc in np.quantile(result.pc, [0.3, 0.6, 1.0]):
        loads = tp.capillary_forces(net, result, pc)
        scale = np.abs(loads.sphere_force).sum()
        assert len(loads.meniscus_throat) > 0
        assert np.abs(loads.net_force).max() < 1e-12 * scale
        # The menisci balance the pressure jumps exactly, the rings are pair forces.
        total = {
            k: loads.sphere_force_by_kind[k].sum(0) + loads.wall_force_by_kind[k].sum(0)
            for k in tp.mechanics.KINDS
        }
        assert np.abs(total["rings"]).max() < 1e-12 * scale
        np.testing.assert_allclose(total["pressure"], -total["menisci"], atol=1e-12 * scale)


def test_trapped_clusters_get_the_menisci_around_them(drained):
    net, result = drained
    loads = tp.capillary_forces(net, result)
    trapped = result.trapped
    assert len(loads.trapped_area) == len(trapped) > 0
    state = result.state_at(result.default_pn())
    mine = state[loads.meniscus_w_pore] == tp.Phase.TRAPPED_WETTING
    assert loads.trapped_area.sum() == pytest.approx(loads.meniscus_area[mine].sum())
    # A cluster touching a drained pore has a meniscus there.
    a, b = net.throat_pores.T
    nw = np.isin(state, NON_WETTING_PHASES)
    for i in range(len(trapped)):
        pores = trapped.pores(i)
        inside = np.isin(a, pores) & nw[b] | np.isin(b, pores) & nw[a]
        assert (loads.trapped_area[i] > 0) == inside.any()


def test_imbibition_states_balance_too(drained):
    net, result = drained
    back = tp.imbibition(net, result)
    path = tp.capillary_path(net, back, back.pc[:: max(1, len(back.pc) // 10)])
    assert path.direction == "imbibition"
    loads = tp.capillary_forces(net, back, back.pc[len(back.pc) // 2])
    assert np.abs(loads.net_force).max() < 1e-12 * np.abs(loads.sphere_force).sum()
    assert np.all(path.a_nw["total"] >= 0)


def test_invariant_under_order_units_translation_and_mirror(packing, drained):
    net, result = drained
    pc = float(np.quantile(result.pc, 0.5))
    ref = tp.capillary_forces(net, result, pc)
    n = packing.n
    c, r, box = packing.centres, packing.radii, packing.box
    perm = np.random.default_rng(5).permutation(n)
    flip = np.diag([-1.0, 1.0, 1.0])
    cases = {
        "order": (tp.Packing(c[perm], r[perm], box), perm, np.eye(3), 1.0),
        "units": (tp.Packing(1e3 * c, 1e3 * r, 1e3 * box), np.arange(n), np.eye(3), 1e3),
        "translation": (tp.Packing(c + 0.01, r, box + 0.01), np.arange(n), np.eye(3), 1.0),
        "mirror": (
            tp.Packing(c @ flip, r, np.sort(box @ flip, axis=0)),
            np.arange(n),
            flip,
            1.0,
        ),
    }
    for name, (moved, order, turn, scale) in cases.items():
        other = tp.PoreNetwork.from_packing(moved)
        res = tp.drainage(other, sigma=SIGMA)
        got = tp.capillary_forces(other, res, pc / scale)
        assert got.sw == pytest.approx(ref.sw, abs=1e-12), name
        assert got.chi == pytest.approx(ref.chi, abs=1e-9), name
        # Forces scale as L with sigma fixed, stresses and a_nw as 1 / L.
        big = np.abs(ref.sphere_force).max()
        np.testing.assert_allclose(
            got.sphere_force, scale * ref.sphere_force[order] @ turn, atol=1e-9 * scale * big
        )
        np.testing.assert_allclose(
            got.stress, turn @ ref.stress @ turn / scale, atol=1e-9 * abs(ref.stress).max()
        )
        for k, v in ref.a_nw.items():
            assert got.a_nw[k] == pytest.approx(v / scale, rel=1e-9), (name, k)
        assert len(got.ring_pairs) == len(ref.ring_pairs), name


def test_bad_input_names_the_problem(drained):
    net, result = drained
    state = result.state_at(1000.0)
    p = np.zeros(net.n_pores)
    with pytest.raises(ValueError, match="state must be an"):
        tp.capillary_loads(net, state[:-1], p, pn=1.0, sigma=SIGMA)
    with pytest.raises(ValueError, match="Phase codes"):
        tp.capillary_loads(net, np.full(net.n_pores, 9), p, pn=1.0, sigma=SIGMA)
    bad = p.copy()
    bad[3] = np.nan
    with pytest.raises(ValueError, match=r"not finite at pores \[3\]"):
        tp.capillary_loads(net, state, bad, pn=1.0, sigma=SIGMA)
    with pytest.raises(ValueError, match="sigma"):
        tp.capillary_loads(net, state, p, pn=1.0, sigma=-1.0)
    with pytest.raises(ValueError, match="pn and pw"):
        tp.capillary_loads(net, state, p, pn=np.inf, sigma=SIGMA)
    with pytest.raises(TypeError, match="PoreNetwork"):
        tp.capillary_loads("net", state, p, pn=1.0, sigma=SIGMA)
    with pytest.raises(ValueError, match="pc must be"):
        tp.capillary_forces(net, result, -5.0)
    with pytest.raises(TypeError, match="DrainageResult or ImbibitionResult"):
        tp.capillary_forces(net, "result")
    small = tp.PoreNetwork.from_packing(tp.fcc_packing(2, radius=1e-3))
    with pytest.raises(ValueError, match="pass the network the result was computed on"):
        tp.capillary_forces(small, result)


def test_outputs_vtk_csv_and_summary(drained, path, tmp_path):
    import meshio

    net, result = drained
    loads = tp.capillary_forces(net, result)
    files = loads.to_vtk(tmp_path / "forces", net)
    mesh = meshio.read(files["spheres"])
    np.testing.assert_allclose(mesh.point_data["capillary_force"], loads.sphere_force)
    assert "chi" in loads.summary() and "a_nw" in loads.summary()
    path.to_csv(tmp_path / "chi.csv")
    lines = (tmp_path / "chi.csv").read_text().splitlines()
    assert lines[0].startswith("pc_pa,sw,chi,") and len(lines) == len(path.pc) + 1


def test_the_thread_count_changes_nothing(drained):
    net, result = drained
    pc = float(np.quantile(result.pc, 0.6))
    one, two = (tp.capillary_forces(net, result, pc, threads=t) for t in (1, 2))
    for name in ("sphere_force", "wall_force", "sphere_moment", "stress"):
        np.testing.assert_array_equal(getattr(one, name), getattr(two, name))
    assert one.chi == two.chi and one.a_nw == two.a_nw
