"""Primary drainage on hand-made networks, invariants, the result object, bad inputs."""

import json
import math
import types

import numpy as np
import pytest

import tetrapore as tp
from tetrapore.displacement import (
    EXCLUDED,
    INVADED,
    NW_RESERVOIR,
    TRAPPED,
    W_RESERVOIR,
    WETTING,
)

TOP, BOTTOM, XLO = 32, 16, 1


def net(throats, pe, walls, volumes=None, centroids=None, dbar=1e-3):
    """A network with exactly the attributes drainage reads (SI units)."""
    walls = np.asarray(walls, dtype=np.uint8)
    m = walls.shape[0]
    pe = np.asarray(pe, dtype=float)
    return types.SimpleNamespace(
        n_pores=m,
        n_throats=len(throats),
        throat_pores=np.asarray(throats, dtype=np.int64).reshape(-1, 2),
        pore_void_volume=np.ones(m) if volumes is None else np.asarray(volumes, float),
        pore_centroid=np.zeros((m, 3)) if centroids is None else np.asarray(centroids, float),
        pore_walls=walls,
        box=np.array([[0.0, 0, 0], [1, 1, 1]]),
        mean_diameter=dbar,
        entry_pressure=lambda sigma, theta: pe * sigma / 0.0728 * math.cos(theta),
    )


def chain():
    # NW(0) - 1 - 2 - 3 - W(4), volumes 1, 2, 3 m^3 for the counted pores.
    return net(
        [[0, 1], [1, 2], [2, 3], [3, 4]],
        [1.0, 3.0, 2.0, 5.0],
        [TOP, 0, 0, 0, BOTTOM],
        volumes=[9, 1, 2, 3, 9],
    )


def test_chain():
    r = tp.drainage(chain())
    # Pc = 1 drains pore 1; Pc = 3 drains 2 and then 3 (Pe 2 < 3) in one jump.
    np.testing.assert_array_equal(r.pc, [0.0, 1.0, 3.0])
    np.testing.assert_allclose(r.sw, [1.0, 5 / 6, 0.0], atol=1e-15)
    np.testing.assert_array_equal(r.invasion_pc, [np.inf, 1, 3, 3, np.inf])
    np.testing.assert_array_equal(r.state, [NW_RESERVOIR, INVADED, INVADED, INVADED, W_RESERVOIR])
    assert r.breakthrough_pc == 5.0  # pore 3 (NW at 3) into the outlet pore through Pe 5
    assert r.residual_sw == 0.0 and len(r.trapped) == 0
    np.testing.assert_allclose(r.p_star, r.pc * 1e-3 / 0.0728)
    # Stepped mode samples the same states.
    s = tp.drainage(chain(), pressures=[0.5, 1.0, 2.9, 3.0, 10.0])
    np.testing.assert_allclose(s.sw, [1, 5 / 6, 5 / 6, 0, 0], atol=1e-15)
    u = tp.drainage(chain(), steps=3)  # uniform 0, 1, 2, 3 (up to the last invasion)
    np.testing.assert_allclose(u.pc, [0, 1, 2, 3])
    np.testing.assert_allclose(u.sw, [1, 5 / 6, 5 / 6, 0], atol=1e-15)


def test_dead_end_traps():
    # NW(0) - 1 - W(3) with a dead end 1 - 2: draining 1 cuts 2 off.
    r = tp.drainage(net([[0, 1], [1, 2], [1, 3]], [1.0, 4.0, 2.0], [TOP, 0, 0, BOTTOM]))
    np.testing.assert_array_equal(r.state, [NW_RESERVOIR, INVADED, TRAPPED, W_RESERVOIR])
    np.testing.assert_array_equal(r.pc, [0, 1])
    np.testing.assert_allclose(r.sw, [1, 0.5])
    assert r.residual_sw == 0.5 and r.breakthrough_pc == 2.0
    assert len(r.trapped) == 1
    np.testing.assert_array_equal(r.trapped.pores(0), [2])
    assert r.trapped.pc_trap[0] == 1.0 and r.trapped.volume[0] == 1.0
    np.testing.assert_allclose(r.trapped.pw(1000.0), [999.0])  # Pw = Pn - Pc_trap
    assert r.state_at(1e9)[2] == TRAPPED and r.state_at(0.99)[2] == WETTING


def test_loop_traps_a_cluster():
    # NW(0) feeds 1 (Pe 1) and 2 (Pe 1.5); 1 and 2 lead to W(5); the cluster
    # {3, 4} hangs on 1 and 2 only: it is cut off when 2 drains, at Pc 1.5.
    throats = [[0, 1], [0, 2], [1, 3], [2, 3], [3, 4], [1, 5], [2, 5]]
    pe = [1.0, 1.5, 2.5, 2.6, 10.0, 3.0, 4.0]
    r = tp.drainage(net(throats, pe, [TOP, 0, 0, 0, 0, BOTTOM], volumes=[1, 1, 1, 2, 3, 1]))
    assert len(r.trapped) == 1
    np.testing.assert_array_equal(r.trapped.pores(0), [3, 4])
    assert r.trapped.pc_trap[0] == 1.5 and r.trapped.volume[0] == 5.0
    np.testing.assert_array_equal(r.state[1:5], [INVADED, INVADED, TRAPPED, TRAPPED])
    np.testing.assert_allclose(r.sw, [1, 6 / 7, 5 / 7])
    assert r.breakthrough_pc == 3.0
    assert r.residual_sw == pytest.approx(5 / 7)


def test_one_haines_jump_drains_a_cluster():
    # A tight throat (Pe 5) guards wide ones: at Pc 5 all of 1, 2, 3 drain.
    throats = [[0, 1], [1, 2], [2, 3], [1, 3], [3, 4]]
    r = tp.drainage(net(throats, [5.0, 1.0, 2.0, 3.0, 10.0], [TOP, 0, 0, 0, BOTTOM]))
    np.testing.assert_array_equal(r.pc, [0, 5])
    np.testing.assert_allclose(r.sw, [1, 0])
    np.testing.assert_array_equal(r.invasion_pc[1:4], [5, 5, 5])
    assert r.breakthrough_pc == 10.0


def test_one_pore_at_a_time_within_a_jump():
    # At Pc 5 the front holds 2 (Pe 1) and 3 (Pe 2); 3 reaches the outlet only
    # through 2, so draining 2 first traps 3 although Pe(3) < Pc.
    throats = [[0, 1], [1, 2], [1, 3], [2, 3], [2, 4]]
    r = tp.drainage(net(throats, [5.0, 1.0, 2.0, 9.0, 9.0], [TOP, 0, 0, 0, BOTTOM]))
    np.testing.assert_array_equal(r.state[1:4], [INVADED, INVADED, TRAPPED])
    assert r.trapped.pc_trap[0] == 5.0
    np.testing.assert_allclose(r.sw, [1, 1 / 3])


def test_closed_sides_and_window():
    # 0 NW, 5 W; 1 touches a side wall and offers the easy path.
    throats = [[0, 1], [1, 5], [0, 2], [2, 3], [3, 5], [1, 2]]
    pe = [1.0, 1.0, 4.0, 4.0, 6.0, 1.0]
    walls = [TOP, XLO, 0, 0, 0, BOTTOM]
    cen = [
        [0.5, 0.5, 0.9],
        [0.05, 0.5, 0.5],
        [0.5, 0.5, 0.6],
        [0.5, 0.5, 0.3],
        [0.9, 0.9, 0.9],
        [0.5, 0.5, 0.1],
    ]
    op = tp.drainage(net(throats, pe, walls, centroids=cen))
    cl = tp.drainage(net(throats, pe, walls, centroids=cen), sides="closed")
    assert op.breakthrough_pc == 1.0 and op.state[1] == INVADED
    assert cl.state[1] == EXCLUDED and cl.breakthrough_pc == 6.0
    assert not cl.counted[1] and op.counted[1]
    # Window: only pore 3's centroid is inside; the drainage itself is unchanged.
    win = tp.drainage(net(throats, pe, walls, centroids=cen), window=(0.4, 0.4, 0.2, 0.6, 0.6, 0.4))
    np.testing.assert_array_equal(win.counted, [False, False, False, True, False, False])
    np.testing.assert_array_equal(win.invasion_pc, op.invasion_pc)
    np.testing.assert_array_equal(win.state, op.state)
    assert win.breakthrough_pc == op.breakthrough_pc


def test_pore_on_both_walls_is_an_inlet():
    r = tp.drainage(net([[0, 1], [1, 2]], [1.0, 2.0], [TOP | BOTTOM, 0, BOTTOM]))
    assert r.state[0] == NW_RESERVOIR and r.breakthrough_pc == 0.0


def test_sigma_theta_scale_pressures_not_saturations():
    a = tp.drainage(chain())
    b = tp.drainage(chain(), sigma=0.0364, theta=math.radians(60))
    np.testing.assert_allclose(b.pc, a.pc * 0.5 * 0.5, rtol=1e-15)
    np.testing.assert_array_equal(b.sw, a.sw)
    np.testing.assert_allclose(b.p_star, a.p_star * 0.5, rtol=1e-12)  # P* = Pc Dbar / sigma


# --- invariants on random networks ------------------------------------------


def random_net(seed, m=2000):
    rng = np.random.default_rng(seed)
    x = rng.random((m, 3))
    # Each pore joined to 2 random pores among its 30 successors in z order:
    # a connected-ish, spatially local random graph.
    order = np.argsort(x[:, 2])
    x = x[order]
    i = np.repeat(np.arange(m), 2)
    j = np.minimum(i + rng.integers(1, 30, i.shape[0]), m - 1)
    keep = i != j
    throats = np.stack([i[keep], j[keep]], axis=1)
    walls = np.zeros(m, dtype=np.uint8)
    for a in range(3):
        walls |= np.where(x[:, a] < 0.05, 1 << (2 * a), 0).astype(np.uint8)
        walls |= np.where(x[:, a] > 0.95, 1 << (2 * a + 1), 0).astype(np.uint8)
    return net(throats, rng.uniform(1, 10, throats.shape[0]), walls, rng.random(m), x)


@pytest.mark.parametrize("sides", ["open", "closed"])
def test_invariants(sides):
    n = random_net(3)
    r = tp.drainage(n, sides=sides)
    assert np.all(np.diff(r.sw) <= 0) and r.sw[0] == 1.0
    assert np.all((r.sw >= 0) & (r.sw <= 1))
    assert np.all(np.diff(r.pc) > 0)
    # A trapped pore never drains, at any Pc; states never go back.
    prev = r.state_at(0.0)
    for pc in np.concatenate((r.pc, [np.inf])):
        s = r.state_at(pc)
        assert not np.any((prev == TRAPPED) & (s != TRAPPED))
        assert not np.any((prev == INVADED) & (s != INVADED))
        prev = s
    np.testing.assert_array_equal(prev, r.state)
    assert np.all(np.isinf(r.invasion_pc[r.state == TRAPPED]))
    if sides == "closed":
        side = ((n.pore_walls & 15) != 0) & ((n.pore_walls & 48) == 0)
        assert np.all(r.state[side] == EXCLUDED)
        assert np.all(np.isinf(r.invasion_pc[side]))
    # Determinism.
    r2 = tp.drainage(n, sides=sides)
    np.testing.assert_array_equal(r.sw, r2.sw)
    np.testing.assert_array_equal(r.trapped.pore_cluster, r2.trapped.pore_cluster)


def test_inputs_unchanged_and_outputs_read_only():
    n = random_net(5, m=300)
    copies = {k: np.copy(getattr(n, k)) for k in ("throat_pores", "pore_void_volume", "pore_walls")}
    r = tp.drainage(n)
    for k, v in copies.items():
        np.testing.assert_array_equal(getattr(n, k), v)
    with pytest.raises(ValueError):
        r.sw[0] = 0.5


# --- the result object ---------------------------------------------------------


def test_csv_dataframe_plot_summary(tmp_path):
    r = tp.drainage(chain())
    r.to_csv(tmp_path / "c.csv")
    lines = (tmp_path / "c.csv").read_text().splitlines()
    assert lines[0] == "pc_pa,p_star,sw"
    back = np.loadtxt(tmp_path / "c.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(back, np.stack([r.pc, r.p_star, r.sw], axis=1))
    df = r.to_dataframe()
    assert list(df.columns) == ["pc_pa", "p_star", "sw"] and len(df) == 3
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ax = r.plot()
    assert ax.get_lines()[0].get_ydata().tolist() == r.p_star.tolist()
    ax2 = r.plot(ax=ax, dimensionless=False)
    assert ax2 is ax
    plt.close("all")
    text = r.summary()
    assert "breakthrough" in text and "residual Sw = 0" in text
    assert "DrainageResult" in repr(r)


# --- bad inputs -------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"sigma": 0.0}, "sigma"),
        ({"sigma": -1.0}, "sigma"),
        ({"theta": math.pi / 2}, "theta"),
        ({"theta": -0.1}, "theta"),
        ({"sides": "permeable"}, "sides"),
        ({"window": (0, 0, 0, 1, 1)}, "6 numbers"),
        ({"window": (0, 0, 1, 1, 1, 0)}, "z0 < z1"),
        ({"window": (0, 0, 0, 1, 1, np.nan)}, "NaN"),
        ({"window": (5, 5, 5, 6, 6, 6)}, "no pore"),
        ({"pressures": [1.0, 3.0, 2.0]}, "increase strictly"),
        ({"pressures": [-1.0, 2.0]}, ">= 0"),
        ({"pressures": []}, "empty"),
        ({"pressures": [1.0], "steps": 3}, "either"),
        ({"continuous": True, "steps": 3}, "continuous"),
        ({"continuous": False}, "needs pressures"),
        ({"steps": 0}, "steps"),
        ({"axis": 3}, "axis"),
        ({"inlet": "top"}, "inlet"),
        ({"threads": -1}, "threads"),
        ({"threads": 1.5}, "threads"),
    ],
)
def test_bad_inputs(kwargs, match):
    with pytest.raises(ValueError, match=match):
        tp.drainage(chain(), **kwargs)


def test_bad_networks():
    with pytest.raises(ValueError, match="non-wetting reservoir"):
        tp.drainage(net([[0, 1]], [1.0], [0, BOTTOM]))
    with pytest.raises(ValueError, match="wetting reservoir"):
        tp.drainage(net([[0, 1]], [1.0], [TOP, 0]))
    with pytest.raises(ValueError, match="no pore"):
        tp.drainage(net([[0, 1]], [1.0], [TOP, BOTTOM]))
    with pytest.raises(ValueError, match="NaN or negative"):
        tp.drainage(net([[0, 1], [1, 2]], [1.0, np.nan], [TOP, 0, BOTTOM]))
    with pytest.raises(ValueError, match="outside"):
        tp.drainage(net([[0, 7]], [1.0], [TOP, 0, BOTTOM]))
    with pytest.raises(TypeError, match="PoreNetwork"):
        tp.drainage(object())
    with pytest.raises(ValueError, match="itself"):
        tp.drainage(net([[1, 1], [0, 1], [1, 2]], [1.0, 1.0, 1.0], [TOP, 0, BOTTOM]))


def test_state_at_rejects_bad_pc():
    r = tp.drainage(chain())
    with pytest.raises(ValueError, match=">= 0"):
        r.state_at(-1.0)
    with pytest.raises(TypeError):
        r.state_at("1")


# --- physical check on a real network (when tetrapore.PoreNetwork exists) --------


@pytest.mark.skipif(not hasattr(tp, "PoreNetwork"), reason="needs tetrapore.PoreNetwork")
@pytest.mark.parametrize("cells", [2, 3])
def test_fcc_closed_sides_breakthrough_at_equilateral_window(cells):
    # Every path from top to bottom crosses a window of three touching spheres.
    packing = tp.fcc_packing(cells=cells, radius=1.0)
    network = tp.PoreNetwork.from_packing(packing)
    r = tp.drainage(network, sigma=1.0, sides="closed")
    window = tp.entry_radius([[0, 0], [2, 0], [1, np.sqrt(3)]], [1, 1, 1]).entry_pressure(1.0)
    assert r.breakthrough_pc == pytest.approx(window, rel=1e-6)
    assert r.breakthrough_pc == pytest.approx(11.3198, abs=1e-4)


# --- the command line (network stage replaced by a hand-made network) -------------


def test_cli_drain_writes_outputs(tmp_path, monkeypatch, fcc):
    import tetrapore.cli.drain as drain_cli
    from tetrapore.cli import main

    path = fcc.save(tmp_path / "fcc.txt")
    monkeypatch.setattr(drain_cli, "_build_network", lambda packing: chain())
    out = tmp_path / "out"
    assert main(["drain", str(path), "--steps", "3", "-o", str(out)]) == 0
    curve = np.loadtxt(out / "curve.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(curve[:, 0], [0, 1, 2, 3])
    np.testing.assert_allclose(curve[:, 2], [1, 5 / 6, 5 / 6, 0], atol=1e-15)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["breakthrough_pa"] == 5.0 and summary["residual_sw"] == 0.0
    assert summary["n_trapped_clusters"] == 0
    assert (summary["n_pores"], summary["n_throats"]) == (5, 4)
    assert set(summary["timings"]) >= {"read_s", "network_s", "drainage_s"}
    with np.load(out / "pores.npz") as z:
        np.testing.assert_array_equal(z["invasion_pc"], [np.inf, 1, 3, 3, np.inf])
    # Bad input ends with a message and exit code 1, not a traceback.
    assert main(["drain", str(path), "--sigma", "-1", "-o", str(out)]) == 1
