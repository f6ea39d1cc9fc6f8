"""The drainage engine and its Python front against stored reference output.

``tests/data/drainage_reference.npz`` holds the full output of the engine and
of `tetrapore.drainage` on a few random graphs built below: with ties in the
entry pressures, closed throats, zero entry pressures, parallel throats,
excluded pores and both reservoirs. The cases without ties (0 and 3) are as
the engine gave them before the speed work (the binary-heap engine at commit
7ee1466); the cases with ties were written again when the tie rule became
one event per threshold level (docs/model.md), after the engine had matched
the brute-force reference on them (tested below). Any rewrite of the engine
must reproduce the file exactly: same invasion order, same trapped clusters
and their numbering, same curve. Regenerate only after such a match:
``python tests/test_displacement_reference.py``.
"""

from __future__ import annotations

import sys
import types
from pathlib import Path

import numpy as np
import pytest

import tetrapore as tp
from test_displacement_bruteforce import FakeNetwork, brute_continuous, roles, threshold_levels
from tetrapore import _core
from tetrapore.displacement import TIE_RTOL, TRAPPED

DATA = Path(__file__).parent / "data" / "drainage_reference.npz"

# (seed, pores, throats a pore, kind of entry pressures)
CASES = [
    (1, 200, 2.0, "uniform"),
    (2, 500, 2.5, "ties"),
    (3, 1500, 2.0, "ties"),
    (4, 3000, 1.6, "uniform"),
    (5, 800, 3.0, "equal"),
    (6, 2000, 2.2, "ties"),
]


def graph(seed, m, per_pore, kind):
    """Random local graph: pores on a line in random 3-D positions, throats
    mostly between near ids (plus some long ones), parallel throats, roles
    of all four kinds."""
    rng = np.random.default_rng(seed)
    nt = int(per_pore * m)
    a = rng.integers(0, m, nt)
    near = a + rng.integers(1, 12, nt)
    far = rng.integers(0, m, nt)
    b = np.where(rng.random(nt) < 0.9, near, far) % m
    keep = a != b
    tpairs = np.stack([a[keep], b[keep]], axis=1)
    dup = tpairs[rng.random(tpairs.shape[0]) < 0.03]  # parallel throats
    tpairs = np.ascontiguousarray(np.concatenate([tpairs, dup[:, ::-1]]).astype(np.int64))
    t = tpairs.shape[0]
    if kind == "uniform":
        pe = rng.uniform(100.0, 1000.0, t)
    elif kind == "ties":
        pe = rng.integers(0, 6, t).astype(float) * 100.0
    else:
        pe = np.full(t, 500.0)
    pe[rng.random(t) < 0.05] = np.inf
    x = rng.random((m, 3))
    walls = np.zeros(m, dtype=np.uint8)
    for ax in range(3):
        walls |= np.where(x[:, ax] < 0.1, 1 << (2 * ax), 0).astype(np.uint8)
        walls |= np.where(x[:, ax] > 0.9, 1 << (2 * ax + 1), 0).astype(np.uint8)
    vol = rng.uniform(0.5, 2.0, m) * 1e-12
    return tpairs, pe, vol, x, walls


def network(case):
    tpairs, pe, vol, x, walls = graph(*case)
    return types.SimpleNamespace(
        n_pores=vol.shape[0],
        n_throats=tpairs.shape[0],
        throat_pores=tpairs,
        pore_void_volume=vol,
        pore_centroid=x,
        pore_walls=walls,
        box=np.array([[0.0] * 3, [1.0] * 3]),
        mean_diameter=1e-3,
        entry_pressure=lambda s, t: pe * (s / 0.0728) * np.cos(t),
    )


def engine_roles(case):
    """Role codes with every kind present: 1 top, 2 bottom, 3 some side pores."""
    *_, walls = graph(*case)
    role = np.zeros(walls.shape[0], dtype=np.uint8)
    role[(walls & 16) != 0] = 2
    role[(walls & 32) != 0] = 1
    role[((walls & 3) != 0) & (role == 0)] = 3
    return role


def outputs(case):
    """Every array the engine and the front produce, by name."""
    tpairs, pe, *_ = graph(*case)
    out = {}
    r = _core.drainage(tpairs, pe, engine_roles(case), None, None, 0.0, TIE_RTOL)
    inv, order, cl, cpc, bt = (
        r[k] for k in ("invasion_pc", "order", "cluster", "cluster_pc", "breakthrough_pc")
    )
    out.update(engine_inv=inv, engine_order=order, engine_cluster=cl, engine_cluster_pc=cpc)
    out["engine_bt"] = np.array([bt])
    net = network(case)
    for sides in ("open", "closed"):
        for kw_name, kw in (("cont", {}), ("steps", {"steps": 7})):
            r = tp.drainage(net, sides=sides, **kw)
            k = f"{sides}_{kw_name}_"
            out[k + "pc"] = r.pc
            out[k + "sw"] = r.sw
            out[k + "inv"] = r.invasion_pc
            out[k + "state"] = r.state
            out[k + "bt"] = np.array([r.breakthrough_pc, r.residual_sw])
            out[k + "cluster"] = r.trapped.pore_cluster
            out[k + "cpc"] = r.trapped.pc_trap
            out[k + "cvol"] = r.trapped.volume
            out[k + "ccount"] = r.trapped.counted_volume
            out[k + "cn"] = r.trapped.n_pores
    r = tp.drainage(net, window=(0.2, 0.2, 0.2, 0.8, 0.8, 0.8), axis="x", inlet="low")
    out["window_sw"] = r.sw
    out["window_state"] = r.state
    out["window_ccount"] = r.trapped.counted_volume
    return out


@pytest.fixture(scope="module")
def reference():
    with np.load(DATA) as z:
        return {k: z[k] for k in z.files}


@pytest.mark.parametrize("i", range(len(CASES)))
def test_engine_and_front_reproduce_reference(reference, i):
    got = outputs(CASES[i])
    names = sorted(k[len(f"c{i}_") :] for k in reference if k.startswith(f"c{i}_"))
    assert names == sorted(got), "the reference and the outputs name different arrays"
    for name in names:
        ref = reference[f"c{i}_{name}"]
        assert got[name].dtype == ref.dtype, name
        np.testing.assert_array_equal(got[name], ref, err_msg=name)


def test_reference_cases_exercise_trapping_and_ties(reference):
    # The comparison means something only if the graphs trap clusters, have
    # Haines jumps of several pores and invade most of the pores.
    for i in range(len(CASES)):
        assert reference[f"c{i}_engine_cluster_pc"].shape[0] >= 3
        assert reference[f"c{i}_engine_order"].shape[0] > 0.2 * CASES[i][1]
    pcs = reference["c2_engine_inv"][reference["c2_engine_order"]]
    assert (np.diff(pcs) == 0).sum() > 10


def test_trapped_cluster_pores_match_a_scan(reference):
    net = network(CASES[2])
    r = tp.drainage(net)
    cl = r.trapped.pore_cluster
    assert len(r.trapped) >= 3
    for i in [*range(len(r.trapped)), -1]:
        expect = np.flatnonzero(cl == (i % len(r.trapped)))
        np.testing.assert_array_equal(r.trapped.pores(i), expect)
        assert r.trapped.pores(i).shape[0] == r.trapped.n_pores[i]
    with pytest.raises(IndexError):
        r.trapped.pores(len(r.trapped))


if __name__ == "__main__":
    arrays = {}
    for i, case in enumerate(CASES):
        for k, v in outputs(case).items():
            arrays[f"c{i}_{k}"] = v
    DATA.parent.mkdir(exist_ok=True)
    np.savez_compressed(DATA, **arrays)
    print(f"wrote {DATA} ({DATA.stat().st_size} bytes, {len(arrays)} arrays)", file=sys.stderr)


@pytest.mark.parametrize("i", [1, 2, 4])
def test_cases_with_ties_match_bruteforce(i):
    # The stored tie cases are what the literal event-by-event simulation gives.
    tpairs, pe, vol, x, walls = graph(*CASES[i])
    net = FakeNetwork(tpairs, pe, vol, x, walls, np.array([[0.0] * 3, [1.0] * 3]))
    for sides in ("open", "closed"):
        res = tp.drainage(net, sides=sides)
        inv, trap, bt, _ = brute_continuous(net, sides)
        interior = roles(net, sides) == 0
        np.testing.assert_array_equal(res.invasion_pc, np.where(interior, inv, np.inf))
        np.testing.assert_array_equal(res.state == TRAPPED, ~np.isnan(trap))
        assert res.breakthrough_pc == bt


@pytest.mark.parametrize("ties", [False, True])
def test_large_graph_without_trapping_is_plain_invasion_percolation(ties):
    # Every interior pore has a throat to one wetting-reservoir pore, so no
    # pore is ever trapped, and the order is invasion percolation by events
    # (every front throat of the lowest threshold level at once, pores in
    # (Pe, throat id) order within an event) with a heap, written here
    # independently; the graph is large enough (> 8192 open throats, a wide
    # span of Pe) for the engine's two-level sort of the entry pressures.
    import heapq

    rng = np.random.default_rng(7)
    n = 4000  # interior pores 0..n-1, NW reservoir n, W reservoir n + 1
    a = rng.integers(0, n, 3 * n)
    b = (a + rng.integers(1, 30, 3 * n)) % n
    pairs = [np.stack([a, b], 1), np.stack([np.full(5, n), rng.integers(0, n, 5)], 1)]
    pairs.append(np.stack([np.arange(n), np.full(n, n + 1)], 1))
    tpairs = np.ascontiguousarray(np.concatenate(pairs).astype(np.int64))
    t = tpairs.shape[0]
    pe = rng.integers(0, 40, t) * 50.0 if ties else rng.lognormal(7.0, 1.0, t)
    pe[rng.random(t) < 0.05] = np.inf
    pe[-n:] = np.where(np.isfinite(pe[-n:]), pe[-n:], 1e9)  # the links to W stay open
    role = np.zeros(n + 2, dtype=np.uint8)
    role[n], role[n + 1] = 1, 2
    r = _core.drainage(tpairs, pe, role, None, None, 0.0, TIE_RTOL)
    inv, order, cluster = r["invasion_pc"], r["order"], r["cluster"]

    adj = [[] for _ in range(n + 2)]
    for k, (u, v) in enumerate(tpairs):
        if np.isfinite(pe[k]):
            adj[u].append((k, v))
            adj[v].append((k, u))
    nw = np.zeros(n + 2, bool)
    nw[n] = True
    level, level_pc = threshold_levels(pe)
    heap = [(level[k], pe[k], k, v) for k, v in adj[n] if role[v] == 0]
    heapq.heapify(heap)
    expect, pc, expect_pc = [], 0.0, np.full(n + 2, np.inf)
    while heap:
        lowest, event = heap[0][0], []
        while heap and heap[0][0] == lowest:
            *_, k, q = heapq.heappop(heap)
            if not nw[q]:
                nw[q] = True
                event.append(q)
                pc = max(pc, level_pc[k])
        for q in event:
            expect.append(q)
            expect_pc[q] = pc
            for k, v in adj[q]:
                if role[v] == 0 and not nw[v]:
                    heapq.heappush(heap, (level[k], pe[k], k, v))
    assert len(expect) > 0.5 * n
    np.testing.assert_array_equal(order, expect)
    np.testing.assert_array_equal(inv, expect_pc)
    unreached = (role == 0) & ~nw
    assert (cluster[~unreached] == -1).all()
