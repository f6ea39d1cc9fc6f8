"""SPEC 5 invariants of primary drainage on networks of real packings."""

import numpy as np
import pytest

import tetrapore as tp
from packings import random_packing
from tetrapore.displacement import EXCLUDED, INVADED, TRAPPED


@pytest.fixture(scope="module", params=["dem", "random"])
def network(request):
    if request.param == "dem":
        packing = tp.generate_packing("culligan2004", 0.45, n=300, seed=4, progress=False)
    else:
        packing = random_packing(500, np.random.default_rng(9), side=5e-3, overlap=1.04)
    return tp.PoreNetwork.from_packing(packing)


@pytest.mark.parametrize("sides", ["open", "closed"])
def test_invariants(network, sides):
    res = tp.drainage(network, sides=sides, continuous=True)
    sw = res.sw
    assert np.all(np.diff(sw) <= 1e-15) and sw[0] == 1.0 and np.all((sw >= 0) & (sw <= 1))
    assert np.all(np.diff(res.pc) >= 0)
    # Stepped at every distinct threshold reached = continuous, state by state.
    levels = np.unique(res.invasion_pc[np.isfinite(res.invasion_pc)])
    stepped = tp.drainage(network, sides=sides, pressures=levels)
    for k in range(0, len(levels), max(1, len(levels) // 25)):
        np.testing.assert_array_equal(stepped.state_at(levels[k]), res.state_at(levels[k]))
    np.testing.assert_allclose(stepped.sw[-1], sw[-1], rtol=1e-12)
    # A trapped pore never drains: once trapped, trapped at every later Pc.
    final = res.state
    for pc in levels[:: max(1, len(levels) // 25)]:
        was = res.state_at(pc) == TRAPPED
        assert np.all(final[was] == TRAPPED)
    # Sw from the states: wetting and trapped counted volume over counted volume.
    v = network.pore_void_volume
    wet = (final != INVADED) & res.counted
    assert res.residual_sw == pytest.approx(v[wet].sum() / v[res.counted].sum(), rel=1e-12)
    if sides == "closed":
        side = np.zeros(network.n_pores, bool)
        for wall in ("xmin", "xmax", "ymin", "ymax"):
            side |= network.touches(wall)
        inner = side & ~network.touches("zmin") & ~network.touches("zmax")
        assert np.all(final[inner] == EXCLUDED) and not np.any(np.isfinite(res.invasion_pc[inner]))


def test_window_changes_only_the_counted_pores(network):
    box = network.box
    mid, half = box.mean(axis=0), 0.3 * (box[1] - box[0])
    window = (*(mid - half), *(mid + half))
    whole = tp.drainage(network, continuous=True)
    part = tp.drainage(network, continuous=True, window=window)
    np.testing.assert_array_equal(whole.invasion_pc, part.invasion_pc)
    np.testing.assert_array_equal(whole.state, part.state)
    inside = np.all(
        (network.pore_centroid >= mid - half) & (network.pore_centroid <= mid + half), axis=1
    )
    np.testing.assert_array_equal(part.counted, whole.counted & inside)
    assert part.breakthrough_pc == whole.breakthrough_pc
