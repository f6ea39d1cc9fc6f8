"""DEM packings of the paper's distribution against Kozeny-Carman (docs/model.md records the
measured ratios; only a broad physical band is asserted)."""

import pytest

import tetrapore as tp
from tetrapore.flow import kozeny_carman


@pytest.mark.slow
@pytest.mark.parametrize("seed", [11, 12, 13])
def test_k_of_dem_packings_is_near_kozeny_carman(seed):
    packing = tp.generate_packing(
        "culligan2004", 0.45, n=300, seed=seed, start_friction=0.15, progress=False
    )
    net = tp.PoreNetwork.from_packing(packing)
    kc = kozeny_carman(packing)
    ratios = [tp.permeability(net, axis).k / kc for axis in "xyz"]
    # A random packing is isotropic: the three axes agree within the scatter of ~300 grains.
    assert max(ratios) / min(ratios) < 1.3
    assert all(0.2 < r < 2.0 for r in ratios), ratios
    # Free-slip walls take their friction away: k rises.
    free = tp.permeability(net, "z", walls="free-slip").k / kc
    assert free > ratios[2]
