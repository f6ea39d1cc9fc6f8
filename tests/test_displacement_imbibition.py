"""The imbibition engine against a literal simulation.

The reference below applies one event at a time as Pc falls and redoes a
breadth-first search for the non-wetting pores linked to the non-wetting
reservoir after every event: the definition of imbibition.h taken word for
word, O(N^2). An event: the highest threshold level among the pores and
throats that can still fill or snap off (linked non-wetting pores; throats
between two linked non-wetting pores); all its members at once.
"""

import numpy as np
import pytest

import tetrapore as tp
from test_displacement_bruteforce import (
    EXC,
    INT,
    NW,
    TIE_RTOL,
    W,
    initial_state,
    random_network,
    roles,
)
from tetrapore import _core


def levels_down(values, pc_start, rtol=TIE_RTOL):
    """Level index and level pressure of each value (sorted downwards): one
    level for every value >= pc_start (at pc_start), then splits wherever
    neighbours differ by more than rtol of the larger magnitude; a level's
    pressure is its smallest member."""
    order = np.argsort(-values, kind="stable")
    level = np.empty(values.shape[0], dtype=np.int64)
    pressure = []
    prev = None
    for i in order:
        v = values[i]
        if prev is None:
            pressure.append(pc_start if v >= pc_start else v)
        elif v >= pc_start:
            pass
        elif prev >= pc_start or prev - v > rtol * max(abs(prev), abs(v)):
            pressure.append(v)
        else:
            pressure[-1] = v
        level[i] = len(pressure) - 1
        prev = v
    return level, np.asarray(pressure)


def brute_imbibition(net, role, nw0, fill, snap, open_, pc_start):
    a, b = net.throat_pores.T
    m, nt = net.n_pores, net.n_throats
    ok = open_ & (role[a] != EXC) & (role[b] != EXC)
    nw = (role == NW) | ((role == INT) & nw0)
    snapped = np.zeros(nt, bool)

    def linked():
        edges = ok & ~snapped & nw[a] & nw[b]
        adj = [[] for _ in range(m)]
        for t in np.flatnonzero(edges):
            adj[a[t]].append(b[t])
            adj[b[t]].append(a[t])
        seen = role == NW
        stack = list(np.flatnonzero(seen))
        while stack:
            p = stack.pop()
            for q in adj[p]:
                if nw[q] and not seen[q]:
                    seen[q] = True
                    stack.append(q)
        return seen

    link = linked()
    pore_el = np.flatnonzero((role == INT) & link & np.isfinite(fill))
    throat_el = np.flatnonzero(
        ok & link[a] & link[b] & ~((role[a] == NW) & (role[b] == NW)) & np.isfinite(snap)
    )
    values = np.concatenate([fill[pore_el], snap[throat_el]])
    level, level_pc = levels_down(values, pc_start)
    pore_level = dict(zip(pore_el.tolist(), level[: len(pore_el)].tolist(), strict=True))
    throat_level = dict(zip(throat_el.tolist(), level[len(pore_el) :].tolist(), strict=True))

    filling = np.full(m, -np.inf)
    snap_pc = np.full(nt, -np.inf)
    trap = np.full(m, np.nan)
    trap[(role == INT) & nw & ~link] = pc_start  # cut off at the start
    pc = pc_start
    while True:
        pores = [p for p, lv in pore_level.items() if nw[p] and link[p]]
        throats = [
            t for t, lv in throat_level.items() if not snapped[t] and link[a[t]] and link[b[t]]
        ]
        lv = [pore_level[p] for p in pores] + [throat_level[t] for t in throats]
        if not lv:
            break
        top = min(lv)
        pc = min(pc, level_pc[top])
        fills = [p for p in pores if pore_level[p] == top]
        cuts = [t for t in throats if throat_level[t] == top]
        nw[fills] = False
        filling[fills] = pc
        for t in cuts:
            snapped[t] = True
            if nw[a[t]] and nw[b[t]]:  # a snap-off next to a pore filled now does nothing
                snap_pc[t] = pc
        link = linked()
        cut_off = (role == INT) & nw & ~link & np.isnan(trap)
        trap[cut_off] = pc
    return filling, snap_pc, trap


def case(seed, ties, start="drained"):
    net = random_network(80 + seed, ties=bool(ties))
    role = roles(net, "open" if seed % 2 else "closed").astype(np.uint8)
    rng = np.random.default_rng(seed)
    if start == "drained":  # the end of a primary drainage
        nw0 = tp.drainage(net, sides="open" if seed % 2 else "closed").state == tp.Phase.NON_WETTING
    else:
        nw0 = (rng.random(net.n_pores) < 0.7) & (role == INT)
    if ties:
        fill = rng.integers(1, 6, net.n_pores) * 100.0
        snap = rng.integers(0, 6, net.n_throats) * 100.0
    else:
        fill = rng.uniform(100.0, 900.0, net.n_pores)
        snap = rng.uniform(50.0, 700.0, net.n_throats)
    snap[rng.random(net.n_throats) < 0.1] = -np.inf
    fill[rng.random(net.n_pores) < 0.05] = -np.inf
    open_ = np.isfinite(net.pe)
    return net, role, nw0, fill, snap, open_


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("ties", [False, True])
@pytest.mark.parametrize("start", ["drained", "random"])
def test_imbibition_matches_bruteforce(seed, ties, start):
    net, role, nw0, fill, snap, open_ = case(seed, ties, start)
    pc_start = 1000.0 if seed < 3 else 450.0
    out = _core.imbibition(
        net.throat_pores, open_.view(np.uint8), snap, role, fill, nw0.view(np.uint8), None,
        pc_start, TIE_RTOL, True,
    )  # fmt: skip
    filling, snap_pc, trap = brute_imbibition(net, role, nw0, fill, snap, open_, pc_start)
    np.testing.assert_array_equal(out["filling_pc"], filling)
    np.testing.assert_array_equal(out["snap_pc"], snap_pc)
    trapped = ~np.isnan(trap)
    cl = out["cluster"]
    np.testing.assert_array_equal(cl >= 0, trapped)
    np.testing.assert_array_equal(out["cluster_pc"][cl[trapped]], trap[trapped])
    # The order lists the filled pores by falling Pc.
    assert np.all(np.diff(out["filling_pc"][out["order"]]) <= 0)
    # The cases have what makes the check worth doing.
    assert trapped.sum() > 0 and np.isfinite(snap_pc).sum() > 0 and (filling > -np.inf).sum() > 5


def test_filling_without_snap_off_traps_nothing_behind_a_linked_front():
    # With no snap-off and every pore fillable, the non-wetting phase is cut
    # off only where fillings surround it; a chain inlet - 1 - 2 - outlet
    # drained whole fills from the outlet side first when its thresholds say
    # so, and the pore next to the inlet cannot be cut off.
    tpairs = np.array([[0, 1], [1, 2], [2, 3]], dtype=np.int64)
    role = np.array([1, 0, 0, 2], dtype=np.uint8)
    nw0 = np.array([0, 1, 1, 0], dtype=np.uint8)
    out = _core.imbibition(
        tpairs, np.ones(3, np.uint8), np.full(3, -np.inf), role, np.array([0, 200.0, 300.0, 0]),
        nw0, None, 500.0, TIE_RTOL, True,
    )  # fmt: skip
    np.testing.assert_array_equal(out["filling_pc"], [-np.inf, 200.0, 300.0, -np.inf])
    assert (out["cluster"] == -1).all()
    # Filling pore 1 first (higher threshold) cuts pore 2 off from the inlet.
    out = _core.imbibition(
        tpairs, np.ones(3, np.uint8), np.full(3, -np.inf), role, np.array([0, 300.0, 200.0, 0]),
        nw0, None, 500.0, TIE_RTOL, True,
    )  # fmt: skip
    np.testing.assert_array_equal(out["filling_pc"], [-np.inf, 300.0, -np.inf, -np.inf])
    assert out["cluster"][2] == 0 and out["cluster_pc"][0] == 300.0


def brute_without_films(net, role, nw0, fill, open_, pc_start, cut0=None):
    """Imbibition without films, literally: after every event a search for the
    wetting pores linked to the outlet and one for the non-wetting pores linked
    to the inlet (across throats not snapped off). An event: the highest
    threshold level among the linked non-wetting pores next to a linked
    wetting pore; all of them fill at once. A wetting cluster cut off at the
    start joins as soon as a pore next to it fills. Levels: the thresholds of
    the interior non-wetting pores with an open throat (as for drainage, the
    set of values alone), at the pressure of their smallest member; Pc is the
    running minimum from pc_start."""
    a, b = net.throat_pores.T
    m = net.n_pores
    ok = open_ & (role[a] != EXC) & (role[b] != EXC)
    nw = (role == NW) | ((role == INT) & nw0)
    cut = np.zeros(net.n_throats, bool) if cut0 is None else cut0 & ok & nw[a] & nw[b]
    adj = [[] for _ in range(m)]
    for t in np.flatnonzero(ok):
        adj[a[t]].append((t, b[t]))
        adj[b[t]].append((t, a[t]))

    def reach(member, seed, blocked):
        seen = seed & member
        queue = list(np.flatnonzero(seen))
        while queue:
            p = queue.pop()
            for t, q in adj[p]:
                if member[q] and not seen[q] and not blocked[t]:
                    seen[q] = True
                    queue.append(q)
        return seen

    has_throat = np.zeros(m, bool)
    has_throat[a[ok]] = has_throat[b[ok]] = True
    fills = (role == INT) & nw & np.isfinite(fill) & has_throat
    values = np.unique(fill[fills])[::-1]  # downwards
    level_of, level_pc = {}, []
    for k, v in enumerate(values):
        if k == 0 or values[k - 1] - v > TIE_RTOL * max(abs(values[k - 1]), abs(v)):
            level_pc.append(v)
        level_pc[-1] = v
        level_of[v] = len(level_pc) - 1

    # A snapped-off throat holds the wetting phase: it parts the non-wetting
    # phase only.
    never = np.zeros(net.n_throats, bool)
    wet = (role != EXC) & ~nw
    cut_off_w = (role == INT) & wet & ~reach(wet, role == W, never)
    filling = np.full(m, -np.inf)
    rejoin = np.full(m, -np.inf)
    trap = np.full(m, np.nan)
    pc = pc_start
    while True:
        wet = (role != EXC) & ~nw
        linked_w = reach(wet, role == W, never)
        rejoin[cut_off_w & linked_w & np.isinf(rejoin)] = pc
        linked_nw = reach(nw, role == NW, cut)
        trap[(role == INT) & nw & ~linked_nw & np.isnan(trap)] = pc
        front = [
            p for p in np.flatnonzero(fills & nw & linked_nw)
            if any(linked_w[q] for _, q in adj[p])
        ]  # fmt: skip
        if not front:
            break
        top = min(level_of[fill[p]] for p in front)
        pc = min(pc, level_pc[top])
        now = [p for p in front if level_of[fill[p]] == top]
        nw[now] = False
        filling[now] = pc
    return filling, rejoin, trap, cut_off_w


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("ties", [False, True])
@pytest.mark.parametrize("start", ["drained", "random"])
@pytest.mark.parametrize("join", ["auto", "forward", "reverse"])  # three ways to one trapping
def test_imbibition_without_films_matches_bruteforce(seed, ties, start, join):
    net, role, nw0, fill, _, open_ = case(seed, ties, start)
    if start == "random":  # patches, some throats snapped off by an earlier imbibition
        nw0 = initial_state(net, seed, role) | (nw0 & (net.pore_centroid[:, 2] > 0.7))
        a, b = net.throat_pores.T
        nw = nw0 | (role == NW)
        cut0 = (np.random.default_rng(seed).random(net.n_throats) < 0.3) & nw[a] & nw[b]
    else:
        cut0 = None
    pc_start = 1000.0 if seed < 3 else 450.0
    out = _core.imbibition(
        net.throat_pores, open_.view(np.uint8), np.full(net.n_throats, -np.inf), role, fill,
        nw0.view(np.uint8), None if cut0 is None else cut0.view(np.uint8), pc_start, TIE_RTOL,
        False, join,
    )  # fmt: skip
    assert (out["trapping_passes"] == 0) == (join == "forward")
    filling, rejoin, trap, cut_off_w = brute_without_films(
        net, role, nw0, fill, open_, pc_start, cut0
    )
    np.testing.assert_array_equal(out["filling_pc"], filling)
    assert (out["snap_pc"] == -np.inf).all()
    trapped = ~np.isnan(trap)
    cl = out["cluster"]
    np.testing.assert_array_equal(cl >= 0, trapped)
    np.testing.assert_array_equal(out["cluster_pc"][cl[trapped]], trap[trapped])
    wl = out["w_cluster"]
    np.testing.assert_array_equal(wl >= 0, cut_off_w)
    np.testing.assert_array_equal(out["w_rejoin_pc"][wl[cut_off_w]], rejoin[cut_off_w])
    # The cases have what makes the check worth doing.
    assert trapped.sum() > 0 and (filling > -np.inf).sum() > 5
    if start == "drained":
        assert cut_off_w.any() and (rejoin[cut_off_w] > -np.inf).any()


@pytest.mark.parametrize("films", [True, False])
@pytest.mark.parametrize("ties", [False, True])
def test_threads_do_not_change_the_imbibition(films, ties):
    # Large enough that the rankings sort on every thread given: past 8192
    # open throats the buckets of thresholds, past 2^17 the events with films
    # (pores and throats), each part by one thread, so the same order on any
    # number.
    net = random_network(75, m=40000, ties=ties)
    role = roles(net, "open").astype(np.uint8)
    rng = np.random.default_rng(7)
    nw0 = ((rng.random(net.n_pores) < 0.7) & (role == INT)).view(np.uint8)
    m = net.n_pores
    fill = rng.integers(1, 6, m) * 100.0 if ties else rng.uniform(100.0, 900.0, m)
    snap = rng.uniform(50.0, 700.0, net.n_throats)
    open_ = np.isfinite(net.pe).view(np.uint8)
    assert net.n_pores + open_.sum() > 2**17
    args = (net.throat_pores, open_, snap, role, fill, nw0, None, 1000.0, TIE_RTOL, films)
    one = _core.imbibition(*args, threads=1)
    assert (one["filling_pc"] > -np.inf).sum() > 1000 and one["cluster_pc"].shape[0] > 10
    for threads in (2, 3, 0):
        other = _core.imbibition(*args, threads=threads)
        for k in one:
            np.testing.assert_array_equal(one[k], other[k], err_msg=f"{k}, {threads} threads")


def test_thresholds_kept_for_the_network_follow_sigma_theta_and_criterion():
    """The imbibition keeps its thresholds for the network, keyed by what they depend
    on: after earlier calls, other sigma, theta, criterion or snap-off model give the
    values computed afresh (sigma halved: every pressure halved exactly), and the
    filling pressures are shared by the snap-off models."""
    from tetrapore.displacement._imbibition import _thresholds
    from tetrapore.network.pore_filling import filling_pressure
    from tetrapore.network.snap_off import snap_off_pressure

    packing = tp.generate_packing("culligan2004", 0.45, n=300, seed=4, progress=False)
    net = tp.PoreNetwork.from_packing(packing)
    drained = tp.drainage(net)
    first = tp.imbibition(net, drained)
    half = tp.imbibition(net, drained, sigma=0.0364, pc_start=0.5 * drained.pc[-1])
    finite = np.isfinite(first.filling_pc)
    assert finite.sum() > 100
    np.testing.assert_array_equal(half.filling_pc[finite], 0.5 * first.filling_pc[finite])
    for sigma, theta, criterion, snap in [
        (0.0728, 0.0, "rings", "rings"),
        (0.0364, 0.0, "rings", "rings"),
        (0.0728, 0.4, "rings", "rings"),
        (0.0728, 0.0, "inscribed", "rings"),
        (0.0728, 0.0, "rings", "section"),
        (0.0728, 0.0, "rings", "off"),
    ]:
        fill, is_open, snap_pc = _thresholds(net, sigma, theta, criterion, snap, 0)
        fresh = tp.PoreNetwork.from_packing(packing)
        np.testing.assert_array_equal(fill, filling_pressure(fresh, sigma, theta, criterion))
        np.testing.assert_array_equal(is_open, np.isfinite(fresh.entry_pressure(sigma, theta)))
        want = (
            np.full(net.n_throats, -np.inf)
            if snap == "off"
            else snap_off_pressure(fresh, sigma, theta, snap)
        )
        np.testing.assert_array_equal(snap_pc, want)
    # The filling pressures do not depend on the snap-off model: one array for all
    # (an imbibition without films after one with them does not compute them again).
    with_films = _thresholds(net, 0.0728, 0.0, "rings", "rings", 0)[0]
    assert _thresholds(net, 0.0728, 0.0, "rings", "off", 0)[0] is with_films


def test_zero_thresholds_of_either_sign_give_one_answer_whatever_the_numbering():
    # Filling thresholds of exactly 0, some written -0.0: with the throats
    # renumbered and the zeros' signs flipped, every pore's pressures are the
    # same, to the sign of a zero (a level of zeros is at +0, whichever member
    # is numbered last: threshold_graph.cpp, key_value). The order within an
    # event and the numbering of trapped clusters follow the throat ids.
    net = random_network(21, m=3000, ties=True)
    role = roles(net, "open").astype(np.uint8)
    rng = np.random.default_rng(0)
    m, t = net.n_pores, net.n_throats
    nw0 = ((rng.random(m) < 0.8) & (role == INT)).view(np.uint8)
    fill = rng.integers(1, 4, m) * 100.0
    fill[rng.random(m) < 0.3] = 0.0
    fill[(fill == 0) & (rng.random(m) < 0.5)] = -0.0
    open_ = np.isfinite(net.pe).view(np.uint8)
    snap = np.full(t, -np.inf)
    perm = rng.permutation(t)

    def run(throats, is_open, fill):
        return _core.imbibition(
            throats, is_open, snap, role, fill, nw0, None, 1000.0, TIE_RTOL, False
        )

    one = run(net.throat_pores, open_, fill)
    other = run(net.throat_pores[perm], open_[perm], np.where(fill == 0, -fill, fill))
    assert (one["filling_pc"] == 0).sum() > 50 and (one["cluster"] >= 0).sum() > 20

    def per_pore(out):  # filling Pc, and the trapping Pc of each trapped pore (NaN: none)
        trapped = np.where(out["cluster"] >= 0, out["cluster_pc"][out["cluster"]], np.nan)
        return {"filling_pc": out["filling_pc"], "trap_pc": trapped, "rejoin": out["w_rejoin_pc"]}

    for k, a in per_pore(one).items():
        b = per_pore(other)[k]
        np.testing.assert_array_equal(np.signbit(a), np.signbit(b), err_msg=k)
        np.testing.assert_array_equal(a, b, err_msg=k)
