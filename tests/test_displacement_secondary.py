"""Drainage from a given state: the front of `tetrapore.drainage(initial=...)`.

The engine is checked against the literal simulation in
test_displacement_bruteforce.py; here the Python front: phase codes in and
out, the curve, the clusters, and the continuation law of a quasi-static
path (stopping at Pc1 and going on from the state reached there changes
nothing).
"""

import numpy as np
import pytest

import tetrapore as tp
from packings import random_packing
from test_displacement_bruteforce import brute_from_state, random_network, roles
from tetrapore.displacement import Phase


@pytest.fixture(scope="module")
def network():
    packing = random_packing(500, np.random.default_rng(9), side=5e-3, overlap=1.04)
    return tp.PoreNetwork.from_packing(packing)


@pytest.mark.parametrize("sides", ["open", "closed"])
def test_going_on_from_a_state_of_the_path_changes_nothing(network, sides):
    primary = tp.drainage(network, sides=sides)
    levels = np.unique(primary.invasion_pc[np.isfinite(primary.invasion_pc)])
    assert len(primary.trapped) > 3
    for p1 in levels[[len(levels) // 4, len(levels) // 2, 3 * len(levels) // 4]]:
        start = primary.state_at(p1)
        went_on = tp.drainage(network, sides=sides, initial=start, pc_start=p1)
        np.testing.assert_array_equal(went_on.state, primary.state)
        np.testing.assert_array_equal(went_on.initial_state, start)
        later = primary.invasion_pc > p1
        np.testing.assert_array_equal(went_on.invasion_pc[later], primary.invasion_pc[later])
        assert np.isinf(went_on.invasion_pc[~later]).all()
        assert went_on.residual_sw == pytest.approx(primary.residual_sw, abs=1e-12)
        assert went_on.breakthrough_pc == max(p1, primary.breakthrough_pc)
        # The curve from p1 on is the primary curve's.
        k = np.searchsorted(primary.pc, p1, side="right") - 1
        np.testing.assert_allclose(went_on.pc, primary.pc[k:], rtol=0, atol=0)
        np.testing.assert_allclose(went_on.sw, primary.sw[k:], rtol=0, atol=1e-12)
        # Clusters cut off after p1 keep their Pc; those cut off before are
        # trapped from the start, with no known history (NaN) from an array.
        for pore in np.flatnonzero(primary.state == Phase.TRAPPED_WETTING)[::7]:
            before = primary.trapped.pc_trap[primary.trapped.pore_cluster[pore]]
            after = went_on.trapped.pc_trap[went_on.trapped.pore_cluster[pore]]
            if before > p1:
                assert after == before
            else:
                assert np.isnan(after)


def test_a_result_as_the_start_carries_the_trapping_pressures(network):
    primary = tp.drainage(network)
    again = tp.drainage(network, initial=primary, pc_start=float(primary.pc[-1]))
    np.testing.assert_array_equal(again.state, primary.state)
    assert not np.isfinite(again.invasion_pc).any()
    cl_a, cl_p = again.trapped.pore_cluster, primary.trapped.pore_cluster
    trapped = cl_p >= 0
    np.testing.assert_array_equal(
        again.trapped.pc_trap[cl_a[trapped]], primary.trapped.pc_trap[cl_p[trapped]]
    )
    assert again.residual_sw == pytest.approx(primary.residual_sw, abs=1e-12)


def test_primary_drainage_is_the_all_wetting_start(network):
    a = tp.drainage(network)
    b = tp.drainage(network, initial=np.zeros(network.n_pores, np.int8))
    for name in ("state", "invasion_pc", "pc", "sw", "initial_state"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    np.testing.assert_array_equal(a.trapped.pore_cluster, b.trapped.pore_cluster)


@pytest.mark.parametrize("seed", range(4))
def test_front_from_state_matches_bruteforce(seed):
    # Phase codes in, phase codes out: drained and reconnected pores are
    # NON_WETTING, cut-off ones TRAPPED_NON_WETTING, trapped wetting ones
    # TRAPPED_WETTING; Sw counts the wetting volume of the counted pores.
    net = random_network(70 + seed, ties=bool(seed % 2))
    role = roles(net, "open")
    rng = np.random.default_rng(seed)
    x = net.pore_centroid
    nw0 = np.zeros(net.n_pores, bool)
    for c in rng.integers(0, net.n_pores, 10):
        nw0 |= np.linalg.norm(x - x[c], axis=1) < 0.12
    nw0 &= role == 0
    codes = np.where(nw0, Phase.NON_WETTING, Phase.WETTING).astype(np.int8)
    res = tp.drainage(net, initial=codes)
    inv, trap, still_nw = brute_from_state(net, role.astype(np.uint8), nw0)
    interior = role == 0
    np.testing.assert_array_equal(res.invasion_pc, np.where(interior, inv, np.inf))
    assert (res.state[still_nw] == Phase.TRAPPED_NON_WETTING).all()
    assert (res.state[~np.isnan(trap)] == Phase.TRAPPED_WETTING).all()
    drained = interior & np.isfinite(inv)
    assert (res.state[drained] == Phase.NON_WETTING).all()
    w = np.where(res.counted, net.pore_void_volume, 0.0)
    wet = np.isin(res.state, (Phase.WETTING, Phase.TRAPPED_WETTING))
    assert res.residual_sw == pytest.approx(w[wet].sum() / w.sum(), abs=1e-12)
    assert res.sw[0] == pytest.approx(w[~nw0].sum() / w.sum(), abs=1e-12)
    assert np.all(np.diff(res.sw) <= 1e-15)
    # Cut-off non-wetting clusters are reported with their volume.
    assert res.trapped_nw.n_pores.sum() == still_nw.sum()
    np.testing.assert_allclose(
        res.trapped_nw.volume.sum(), net.pore_void_volume[still_nw].sum(), rtol=1e-12
    )


def test_bad_initial_states_are_refused(network):
    m = network.n_pores
    with pytest.raises(ValueError, match="integer phase codes"):
        tp.drainage(network, initial=np.zeros(m - 1, np.int8))
    with pytest.raises(ValueError, match="integer phase codes"):
        tp.drainage(network, initial=np.zeros(m))
    for dtype in (np.int8, np.int64):  # int8 codes are read by a table, others by np.isin
        for code in (Phase.EXCLUDED, -1, 7):
            with pytest.raises(ValueError, match="no phase"):
                tp.drainage(network, initial=np.full(m, code, dtype))
    with pytest.raises(ValueError, match="pc_start"):
        tp.drainage(network, pc_start=-1.0)


def test_save_and_load_keep_the_start(network, tmp_path):
    primary = tp.drainage(network)
    p1 = float(np.median(primary.invasion_pc[np.isfinite(primary.invasion_pc)]))
    res = tp.drainage(network, initial=primary.state_at(p1), pc_start=p1)
    back = tp.DrainageResult.load(res.save(tmp_path / "r.npz"))
    np.testing.assert_array_equal(back.initial_state, res.initial_state)
    assert back.pc_start == p1
    np.testing.assert_array_equal(back.state_at(p1), res.state_at(p1))
    np.testing.assert_array_equal(back.trapped.pc_trap, res.trapped.pc_trap)
