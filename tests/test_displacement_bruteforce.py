"""The drainage engine against a literal brute-force simulation.

The reference below invades one event at a time and redoes a breadth-first
search for the wetting clusters linked to the wetting reservoir after every
single event: the definition of SPEC 5.2-5.3 with the tie rule of
docs/model.md taken word for word, O(N^2). An event: the lowest threshold
level among the throats of the non-wetting front, and every front throat of
that level drains its pore, all at once. Levels: the sorted entry pressures
split wherever two neighbours differ by more than tie_rtol of the larger;
a level's pressure is its largest member.
"""

from collections import deque
from dataclasses import dataclass

import numpy as np
import pytest
from scipy.spatial import cKDTree

import tetrapore as tp
from tetrapore import _core
from tetrapore.displacement import INVADED, TRAPPED

INT, NW, W, EXC = 0, 1, 2, 3
TIE_RTOL = 1e-9


def threshold_levels(pe, rtol=TIE_RTOL):
    """(level index, level pressure) of every throat; -1 and inf where Pe is inf."""
    finite = np.isfinite(pe)
    values = np.unique(pe[finite])
    index, top, levels = [], [], -1
    for k, v in enumerate(values):
        if k == 0 or v - values[k - 1] > rtol * v:
            levels += 1
            top.append(v)
        top[-1] = v
        index.append(levels)
    index = np.asarray(index, dtype=np.int64)
    level = np.full(pe.shape[0], -1)
    level[finite] = index[np.searchsorted(values, pe[finite])]
    pressure = np.where(finite, np.asarray([*top, np.inf])[level], np.inf)
    return level, pressure


@dataclass
class FakeNetwork:
    """Exactly the attributes `tetrapore.drainage` reads from a PoreNetwork."""

    throat_pores: np.ndarray
    pe: np.ndarray
    pore_void_volume: np.ndarray
    pore_centroid: np.ndarray
    pore_walls: np.ndarray
    box: np.ndarray
    mean_diameter: float = 1e-3

    @property
    def n_pores(self):
        return self.pore_void_volume.shape[0]

    @property
    def n_throats(self):
        return self.throat_pores.shape[0]

    def entry_pressure(self, sigma, theta):
        # Scaling with sigma cos(theta) as an MS-P threshold does.
        return self.pe * (sigma / 0.0728) * np.cos(theta)


def random_network(seed, m=300, k=4, ties=False):
    """Random geometric graph in the unit cube (k nearest neighbours).

    ties: False, continuous entry pressures; True, exact ties (four values);
    "near", the same four values each off by up to 1e-12 relative (ties of
    one cause computed along different paths of round-off).
    """
    rng = np.random.default_rng(seed)
    x = rng.random((m, 3))
    _, nb = cKDTree(x).query(x, k + 1)
    pairs = {(min(i, j), max(i, j)) for i in range(m) for j in nb[i, 1:]}
    throats = np.array(sorted(pairs), dtype=np.int64)
    rng.shuffle(throats)
    t = throats.shape[0]
    pe = rng.integers(1, 5, t).astype(float) if ties else rng.uniform(100.0, 1000.0, t)
    if ties == "near":
        pe *= 1 + rng.uniform(-1e-12, 1e-12, t)
    pe[rng.random(t) < 0.05] = np.inf
    walls = np.zeros(m, dtype=np.uint8)
    for a in range(3):
        walls |= np.where(x[:, a] < 0.12, 1 << (2 * a), 0).astype(np.uint8)
        walls |= np.where(x[:, a] > 0.88, 1 << (2 * a + 1), 0).astype(np.uint8)
    box = np.array([[0.0, 0, 0], [1, 1, 1]])
    vol = rng.uniform(0.5, 2.0, m) * 1e-12
    return FakeNetwork(throats, pe, vol, x, walls, box)


def roles(net, sides):
    w = net.pore_walls
    role = np.full(net.n_pores, INT)
    role[(w & 16) != 0] = W
    role[(w & 32) != 0] = NW
    if sides == "closed":
        role[((w & 15) != 0) & (role == INT)] = EXC
    return role


class Brute:
    def __init__(self, net, sides, role=None):
        self.role = roles(net, sides) if role is None else role
        self.a, self.b = net.throat_pores.T
        r = self.role
        self.open = np.isfinite(net.pe) & (r[self.a] != EXC) & (r[self.b] != EXC)
        self.pe = net.pe
        # Levels of the thresholds that take part: open throats only.
        self.level, self.level_pc = threshold_levels(np.where(self.open, net.pe, np.inf))
        self.adj = [[] for _ in range(net.n_pores)]
        for t in np.flatnonzero(self.open):
            self.adj[self.a[t]].append(self.b[t])
            self.adj[self.b[t]].append(self.a[t])
        self.nw = r == NW

    def linked(self):
        """Wetting pores linked to the wetting reservoir (BFS)."""
        wet = ((self.role == INT) & ~self.nw) | (self.role == W)
        seen = self.role == W
        queue = deque(np.flatnonzero(seen))
        while queue:
            p = queue.popleft()
            for q in self.adj[p]:
                if wet[q] and not seen[q]:
                    seen[q] = True
                    queue.append(q)
        return seen & (self.role == INT)

    def candidates(self, linked):
        a, b = self.a, self.b
        ok_b = self.open & self.nw[a] & linked[b]
        ok_a = self.open & self.nw[b] & linked[a]
        target = np.where(ok_b, b, a)
        return ok_a | ok_b, target

    def invade_event(self, linked, limit):
        """Every front throat of the lowest level drains its pore, all at once."""
        mask, target = self.candidates(linked)
        mask &= self.level_pc <= limit
        if not mask.any():
            return None
        lowest = self.level[mask].min()
        pores = np.unique(target[mask & (self.level == lowest)])
        self.nw[pores] = True
        return pores, self.level_pc[mask][self.level[mask] == lowest][0]


def brute_continuous(net, sides, role=None):
    br = Brute(net, sides, role)
    m = net.n_pores
    inv = np.full(m, np.inf)
    trap = np.full(m, np.nan)
    linked = br.linked()
    trap[(br.role == INT) & ~linked] = 0.0
    pc, bt, events = 0.0, np.inf, []
    to_w = br.open & (br.role[br.a] == W) | br.open & (br.role[br.b] == W)
    while True:
        mask, _ = br.candidates(linked)
        e1 = br.level_pc[mask].min() if mask.any() else np.inf
        nw_to_w = to_w & (br.nw[br.a] | br.nw[br.b])
        e2 = br.level_pc[nw_to_w].min() if nw_to_w.any() else np.inf
        if np.isinf(bt) and np.isfinite(e2) and e2 <= e1:
            bt = max(pc, e2)
        got = br.invade_event(linked, np.inf)
        if got is None:
            break
        q, pe = got
        pc = max(pc, pe)
        inv[q] = pc
        linked = br.linked()
        newly = (br.role == INT) & ~br.nw & ~linked & np.isnan(trap)
        trap[newly] = pc
        events.append((pc, br.nw.copy()))
    return inv, trap, bt, events


def brute_stepped(net, sides, pressures):
    br = Brute(net, sides)
    states = []
    for p in pressures:
        while True:
            linked = br.linked()
            if br.invade_event(linked, p) is None:
                break
        trapped = (br.role == INT) & ~br.nw & ~linked
        states.append((br.nw & (br.role == INT), trapped))
    return states


def sw_of(net, res, nw_interior):
    w = np.where(res.counted, net.pore_void_volume, 0.0)
    return w[~nw_interior].sum() / w.sum()


CASES = [(s, sides, ties) for s in range(4) for sides in ("open", "closed") for ties in (False,)]
CASES += [(10, "open", True), (11, "closed", True), (12, "open", "near"), (13, "closed", "near")]


@pytest.mark.parametrize(("seed", "sides", "ties"), CASES)
def test_continuous_matches_bruteforce(seed, sides, ties):
    _assert_continuous_matches_bruteforce(random_network(seed, ties=ties), sides)


@pytest.mark.parametrize("ties", [False, True])
def test_pores_of_many_throats_match_bruteforce(ties):
    # 12 nearest neighbours: pores of 12 to 25 throats, past the engine's 4
    # adjacency slots a pore (the rest in its overflow list, in order).
    net = random_network(40, m=160, k=12, ties=ties)
    assert np.bincount(net.throat_pores.ravel()).max() > 12
    _assert_continuous_matches_bruteforce(net, "open")


def _assert_continuous_matches_bruteforce(net, sides):
    res = tp.drainage(net, sides=sides)
    inv, trap, bt, events = brute_continuous(net, sides)
    np.testing.assert_array_equal(res.invasion_pc, np.where(roles(net, sides) == INT, inv, np.inf))
    assert res.breakthrough_pc == bt
    # Trapped pores and the Pc at which each was cut off.
    is_trapped = ~np.isnan(trap)
    np.testing.assert_array_equal(res.state == TRAPPED, is_trapped)
    np.testing.assert_array_equal(
        res.trapped.pc_trap[res.trapped.pore_cluster[is_trapped]], trap[is_trapped]
    )
    np.testing.assert_array_equal(res.state == INVADED, np.isfinite(inv))
    # Clusters are the components of the trapped pores.
    br = Brute(net, sides)
    comp = np.full(net.n_pores, -1)
    for start in np.flatnonzero(is_trapped):
        if comp[start] >= 0:
            continue
        comp[start] = start
        stack = [start]
        while stack:
            p = stack.pop()
            for q in br.adj[p]:
                if is_trapped[q] and comp[q] < 0:
                    comp[q] = start
                    stack.append(q)
    cl = res.trapped.pore_cluster
    pairs = {(int(c), int(k)) for c, k in zip(comp[is_trapped], cl[is_trapped], strict=True)}
    assert (
        len(pairs) == len({c for c, _ in pairs}) == len({k for _, k in pairs}) == len(res.trapped)
    )
    # The curve: one point after every jump (the last event at each Pc).
    pts = {}
    for pc, nw in events:
        pts[pc] = sw_of(net, res, nw & (roles(net, sides) == INT))
    pcs = sorted(pts)
    if not pcs or pcs[0] > 0:
        pcs = [0.0, *pcs]
        pts[0.0] = 1.0
    np.testing.assert_array_equal(res.pc, pcs)
    np.testing.assert_allclose(res.sw, [pts[p] for p in pcs], rtol=0, atol=1e-12)
    assert res.residual_sw == pytest.approx(res.sw[-1], abs=1e-12)


@pytest.mark.parametrize(
    ("seed", "sides", "ties"),
    [(20, "open", False), (21, "closed", False), (22, "open", True), (23, "closed", "near")],
)
def test_stepped_every_threshold_matches_bruteforce(seed, sides, ties):
    net = random_network(seed, m=160, ties=ties)
    pe = net.entry_pressure(0.0728, 0.0)
    pressures = np.unique(np.concatenate(([0.0], pe[np.isfinite(pe)])))
    stepped = tp.drainage(net, sides=sides, pressures=pressures)
    cont = tp.drainage(net, sides=sides)
    brute = brute_stepped(net, sides, pressures)
    for p, sw, (nw, trapped) in zip(pressures, stepped.sw, brute, strict=True):
        s = cont.state_at(p)
        np.testing.assert_array_equal(s == INVADED, nw)
        np.testing.assert_array_equal(s == TRAPPED, trapped)
        np.testing.assert_array_equal(stepped.state_at(p), s)
        assert sw == pytest.approx(sw_of(net, stepped, nw), abs=1e-12)
    # The stepped curve at every threshold passes through every jump of the continuous one.
    at = np.searchsorted(pressures, cont.pc)
    np.testing.assert_array_equal(pressures[at], cont.pc)
    np.testing.assert_allclose(stepped.sw[at], cont.sw, rtol=0, atol=1e-12)


def relabelled(net, seed):
    """The same graph with pores and throats renumbered and throat ends swapped."""
    rng = np.random.default_rng(seed)
    m, t = net.n_pores, net.n_throats
    new_of_old = rng.permutation(m)
    old_of_new = np.argsort(new_of_old)
    throat_perm = rng.permutation(t)
    pairs = new_of_old[net.throat_pores[throat_perm]]
    flip = rng.random(t) < 0.5
    pairs[flip] = pairs[flip, ::-1]
    return (
        FakeNetwork(
            np.ascontiguousarray(pairs),
            net.pe[throat_perm],
            net.pore_void_volume[old_of_new],
            net.pore_centroid[old_of_new],
            net.pore_walls[old_of_new],
            net.box,
        ),
        new_of_old,
    )


@pytest.mark.parametrize(("seed", "ties"), [(30, True), (31, "near"), (32, False)])
@pytest.mark.parametrize("sides", ["open", "closed"])
def test_numbering_does_not_change_the_drainage(seed, ties, sides):
    # The tie rule is a property of the set of thresholds: renumbering pores
    # and throats gives the same state, invasion Pc and trapping Pc of every
    # pore, the same curve and the same breakthrough.
    net = random_network(seed, ties=ties)
    ref = tp.drainage(net, sides=sides)
    assert len(ref.trapped) >= 2 and (ref.state == INVADED).sum() > 50
    for k in range(3):
        other, new_of_old = relabelled(net, 100 * seed + k)
        got = tp.drainage(other, sides=sides)
        np.testing.assert_array_equal(got.state[new_of_old], ref.state)
        np.testing.assert_array_equal(got.invasion_pc[new_of_old], ref.invasion_pc)
        cl_ref, cl_got = ref.trapped.pore_cluster, got.trapped.pore_cluster[new_of_old]
        np.testing.assert_array_equal(cl_got >= 0, cl_ref >= 0)
        trapped = cl_ref >= 0
        np.testing.assert_array_equal(
            got.trapped.pc_trap[cl_got[trapped]], ref.trapped.pc_trap[cl_ref[trapped]]
        )
        np.testing.assert_array_equal(got.pc, ref.pc)
        np.testing.assert_allclose(got.sw, ref.sw, rtol=0, atol=1e-14)
        assert got.breakthrough_pc == ref.breakthrough_pc


def test_levels_join_round_off_and_split_real_differences():
    # Thresholds 1e-12 apart are one level (at the larger), 1e-6 apart are two;
    # a chain of close values is one level even when its ends are further apart.
    pe = np.array([100.0, 100.0 * (1 + 1e-12), 100.0 * (1 + 1e-6), 200.0, np.inf])
    level, pressure = threshold_levels(pe)
    np.testing.assert_array_equal(level, [0, 0, 1, 2, -1])
    np.testing.assert_array_equal(pressure, [pe[1], pe[1], pe[2], 200.0, np.inf])
    chain = 100.0 * (1 + 0.8e-9 * np.arange(5))
    assert (threshold_levels(chain)[0] == 0).all()


def test_boundary_masks_are_an_input():
    # A partial inlet (only the top pores of one half, as when only some
    # pores of the top layer meet the non-wetting phase), an outlet in the
    # other half of the bottom and excluded pores anywhere: the engine
    # follows the masks, as the literal simulation with the same roles does.
    net = random_network(40, ties=True)
    x, w = net.pore_centroid, net.pore_walls
    rng = np.random.default_rng(40)
    nw_res = ((w & 32) != 0) & (x[:, 0] < 0.5)
    w_res = ((w & 16) != 0) & (x[:, 0] > 0.3) & ~nw_res
    excluded = (rng.random(net.n_pores) < 0.05) & ~nw_res & ~w_res
    bc = tp.BoundaryConditions(nw_res, w_res, excluded)
    res = tp.drainage(net, boundary=bc)
    role = np.select([nw_res, w_res, excluded], [NW, W, EXC], INT)
    inv, trap, bt, _ = brute_continuous(net, "open", role)
    np.testing.assert_array_equal(res.invasion_pc, np.where(role == INT, inv, np.inf))
    np.testing.assert_array_equal(res.state == TRAPPED, ~np.isnan(trap))
    assert res.breakthrough_pc == bt
    assert (res.state == INVADED).sum() > 20 and len(res.trapped) >= 1
    # The masks from the walls are what sides, axis and inlet build.
    for sides in ("open", "closed"):
        walls = tp.BoundaryConditions.from_walls(net, axis="z", inlet="high", sides=sides)
        a, b = tp.drainage(net, boundary=walls), tp.drainage(net, sides=sides)
        np.testing.assert_array_equal(a.state, b.state)
        np.testing.assert_array_equal(a.invasion_pc, b.invasion_pc)


def test_boundary_masks_are_checked():
    net = random_network(41)
    top, bottom = (net.pore_walls & 32) != 0, (net.pore_walls & 16) != 0
    none = np.zeros(net.n_pores, bool)
    with pytest.raises(ValueError, match="both nw_reservoir and w_reservoir"):
        tp.BoundaryConditions(top, top, none)
    with pytest.raises(ValueError, match="one flag a pore"):
        tp.BoundaryConditions(top, bottom[:-1], none)
    with pytest.raises(ValueError, match="boolean"):
        tp.BoundaryConditions(top.astype(int), bottom, none)
    with pytest.raises(ValueError, match="inlet is empty"):
        tp.BoundaryConditions(none, bottom, none)
    bc = tp.BoundaryConditions(top & ~bottom, bottom & ~top, none)
    with pytest.raises(ValueError, match="either boundary or sides"):
        tp.drainage(net, boundary=bc, sides="closed")
    ten = np.arange(10)
    small = tp.BoundaryConditions(ten == 0, ten == 1, ten > 8)
    with pytest.raises(ValueError, match="masks of 10 pores for a network of 300"):
        tp.drainage(net, boundary=small)


def brute_from_state(net, role, nw0, pc_start=0.0, cut0=None):
    """Drainage from an initial state, literally: after every event a search
    for the wetting pores linked to the wetting reservoir and for the
    non-wetting pores linked to the non-wetting reservoir (a cut-off
    non-wetting cluster joins as soon as it touches the linked phase). A
    snapped-off throat (`cut0`, between two non-wetting pores) joins nothing
    until the linked phase enters it at its threshold level: an event like
    an invasion."""
    a, b = net.throat_pores.T
    m = net.n_pores
    open_ = np.isfinite(net.pe) & (role[a] != EXC) & (role[b] != EXC)
    nw = (role == NW) | ((role == INT) & nw0)
    level, level_pc = threshold_levels(np.where(open_, net.pe, np.inf))
    cut = np.zeros(net.n_throats, bool) if cut0 is None else cut0 & open_ & nw[a] & nw[b]
    adj = [[] for _ in range(m)]
    for t in np.flatnonzero(open_):
        adj[a[t]].append((t, b[t]))
        adj[b[t]].append((t, a[t]))

    def reach(member, seed):
        seen = seed & member
        queue = deque(np.flatnonzero(seen))
        while queue:
            p = queue.popleft()
            for t, q in adj[p]:
                if member[q] and not seen[q] and not cut[t]:
                    seen[q] = True
                    queue.append(q)
        return seen

    inv = np.full(m, np.inf)
    trap = np.full(m, np.nan)
    pc = pc_start
    cut_off = nw0 & ~reach(nw, role == NW)
    while True:
        linked_nw = reach(nw, role == NW)
        newly = linked_nw & np.isinf(inv) & cut_off
        inv[newly] = pc  # reconnected
        linked_w = reach(~nw & (role != EXC), role == W)
        trapped_now = (role == INT) & ~nw & ~linked_w & np.isnan(trap)
        trap[trapped_now] = pc
        ok_b = open_ & linked_nw[a] & linked_w[b] & (role[b] == INT)
        ok_a = open_ & linked_nw[b] & linked_w[a] & (role[a] == INT)
        enter = cut & (linked_nw[a] ^ linked_nw[b])  # into a cut-off cluster
        cand = ok_a | ok_b | enter
        if not cand.any():
            break
        lowest = level[cand].min()
        pick = cand & (level == lowest)
        pc = max(pc, level_pc[pick][0])
        drain = pick & (ok_a | ok_b)
        pores = np.unique(np.where(ok_b, b, a)[drain])
        nw[pores] = True
        inv[pores] = pc
        cut[pick & enter] = False
    still_nw = cut_off & np.isinf(inv)
    return inv, trap, still_nw


def initial_state(net, seed, role):
    """Non-wetting patches: balls around random pores, some touching the inlet."""
    rng = np.random.default_rng(seed)
    x = net.pore_centroid
    nw0 = np.zeros(net.n_pores, bool)
    for c in rng.integers(0, net.n_pores, 12):
        nw0 |= np.linalg.norm(x - x[c], axis=1) < rng.uniform(0.05, 0.15)
    return nw0 & (role == INT)


@pytest.mark.parametrize("seed", range(8))
@pytest.mark.parametrize("ties", [False, True])
@pytest.mark.parametrize("join", ["auto", "forward", "reverse"])  # three ways to one trapping
def test_drainage_from_any_state_matches_bruteforce(seed, ties, join):
    net = random_network(50 + seed, ties=ties)
    role = roles(net, "open" if seed % 2 else "closed").astype(np.uint8)
    nw0 = initial_state(net, seed, role)
    # Half the cases start at a Pc above the lowest thresholds (a reversal point).
    pc_start = 0.0 if seed < 4 else float(np.quantile(net.pe[np.isfinite(net.pe)], 0.2))
    nw8 = nw0.astype(np.uint8)
    out = _core.drainage(net.throat_pores, net.pe, role, nw8, None, pc_start, TIE_RTOL, join)
    assert (out["trapping_passes"] == 0) == (join == "forward")
    inv, trap, still_nw = brute_from_state(net, role, nw0, pc_start)
    np.testing.assert_array_equal(out["invasion_pc"], inv)
    trapped = ~np.isnan(trap)
    np.testing.assert_array_equal(out["cluster"] >= 0, trapped)
    np.testing.assert_array_equal(out["cluster_pc"][out["cluster"][trapped]], trap[trapped])
    np.testing.assert_array_equal(out["nw_cluster"] >= 0, still_nw)
    # The state has what makes the check worth doing.
    assert nw0.sum() > 5 and trapped.sum() > 0
    reconnected = nw0 & np.isfinite(inv)
    assert reconnected.any() or still_nw.any()


def test_primary_drainage_is_drainage_from_the_wetting_state():
    net = random_network(60, ties=True)
    role = roles(net, "open").astype(np.uint8)
    none = np.zeros(net.n_pores, np.uint8)
    a = _core.drainage(net.throat_pores, net.pe, role, None, None, 0.0, TIE_RTOL)
    b = _core.drainage(net.throat_pores, net.pe, role, none, None, 0.0, TIE_RTOL)
    for k in a:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)



@pytest.mark.parametrize("ties", [False, True, "near"])
def test_threads_do_not_change_the_drainage(ties):
    # Past 8192 open throats the ranking sorts buckets of thresholds on the
    # threads given: each bucket by one thread, so the same ranks on any number.
    net = random_network(70, m=6000, ties=ties)
    assert np.isfinite(net.pe).sum() > 8192
    role = roles(net, "open").astype(np.uint8)
    args = (net.throat_pores, net.pe, role, None, None, 0.0, TIE_RTOL, "auto")
    one = _core.drainage(*args, threads=1)
    assert np.isfinite(one["invasion_pc"]).sum() > 1000 and one["cluster_pc"].shape[0] > 10
    for threads in (2, 3, 0):
        other = _core.drainage(*args, threads=threads)
        for k in one:
            np.testing.assert_array_equal(one[k], other[k], err_msg=f"{k}, {threads} threads")
    a, b = tp.drainage(net, threads=1), tp.drainage(net, threads=2)
    np.testing.assert_array_equal(a.state, b.state)
    np.testing.assert_array_equal(a.sw, b.sw)


@pytest.mark.parametrize("threads", [1, 2, 0])
def test_threads_do_not_change_which_error_is_reported(threads):
    # The entry pressures are checked beside the other checks on two threads:
    # with both wrong, the error is still the one a check in sequence meets first.
    net = random_network(70, m=6000)
    role = roles(net, "open").astype(np.uint8)
    pe = net.pe.copy()
    pe[net.n_throats - 1] = np.nan
    with pytest.raises(ValueError, match=f"throat {net.n_throats - 1} has a NaN"):
        _core.drainage(net.throat_pores, pe, role, None, None, 0.0, TIE_RTOL, threads=threads)
    with pytest.raises(ValueError, match="pc_start must be a finite"):
        _core.drainage(net.throat_pores, pe, role, None, None, -1.0, TIE_RTOL, threads=threads)


@pytest.mark.parametrize("join", ["auto", "forward", "reverse"])
def test_threads_do_not_change_the_secondary_drainage(join):
    # From a state with non-wetting pores (some throats snapped off between
    # them) the searches of the two linked phases run on two threads, and so
    # does the work that waits for no event beside the invasion with trapping.
    net = random_network(71, m=6000, ties=True)
    role = roles(net, "open").astype(np.uint8)
    nw0 = initial_state(net, 0, role)
    a, b = net.throat_pores.T
    nw = nw0 | (role == NW)
    cut0 = (np.random.default_rng(0).random(net.n_throats) < 0.2) & nw[a] & nw[b]
    args = (net.throat_pores, net.pe, role, nw0.astype(np.uint8), cut0.astype(np.uint8), 0.0,
            TIE_RTOL, join)  # fmt: skip
    one = _core.drainage(*args, threads=1)
    # Some cut-off clusters rejoin, some stay cut off, some wetting pores trap.
    reconnected = nw0 & np.isfinite(one["invasion_pc"])
    assert reconnected.any() and one["n_nw_clusters"] > 0 and one["cluster_pc"].shape[0] > 10
    assert np.isfinite(one["breakthrough_pc"])
    for threads in (2, 3, 0):
        other = _core.drainage(*args, threads=threads)
        for k in one:
            np.testing.assert_array_equal(one[k], other[k], err_msg=f"{k}, {threads} threads")

@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("join", ["auto", "forward", "reverse"])
def test_drainage_with_snapped_off_throats_matches_bruteforce(seed, join):
    # Throats snapped off between non-wetting pores (as an imbibition leaves
    # them) keep the clusters on their two sides apart until entered again.
    net = random_network(90 + seed, ties=bool(seed % 2))
    role = roles(net, "open").astype(np.uint8)
    nw0 = initial_state(net, seed, role)
    rng = np.random.default_rng(seed)
    a, b = net.throat_pores.T
    nw = nw0 | (role == NW)
    cut0 = (rng.random(net.n_throats) < 0.8) & nw[a] & nw[b]
    out = _core.drainage(
        net.throat_pores, net.pe, role, nw0.astype(np.uint8), cut0.astype(np.uint8), 0.0,
        TIE_RTOL, join,
    )  # fmt: skip
    inv, trap, still_nw = brute_from_state(net, role, nw0, 0.0, cut0)
    np.testing.assert_array_equal(out["invasion_pc"], inv)
    trapped = ~np.isnan(trap)
    np.testing.assert_array_equal(out["cluster"] >= 0, trapped)
    np.testing.assert_array_equal(out["cluster_pc"][out["cluster"][trapped]], trap[trapped])
    np.testing.assert_array_equal(out["nw_cluster"] >= 0, still_nw)
    # The cuts matter: without them more of the non-wetting phase is linked.
    free = _core.drainage(
        net.throat_pores, net.pe, role, nw0.astype(np.uint8), None, 0.0, TIE_RTOL
    )
    assert cut0.sum() > 5 and not np.array_equal(free["invasion_pc"], out["invasion_pc"])


@pytest.mark.parametrize("seed", range(4))
def test_join_trapping_ways_agree_on_larger_graphs(seed):
    # Graphs ten times those of the brute force, where the searches for a
    # certificate (join_trapping="auto") run longer: the reverse passes
    # (iterated to consistency) and the forward search agree with them.
    net = random_network(1000 + seed, m=3000, ties=(False, True)[seed % 2])
    role = roles(net, "open" if seed % 2 else "closed").astype(np.uint8)
    nw0 = initial_state(net, seed, role)
    rng = np.random.default_rng(seed)
    a, b = net.throat_pores.T
    nw = nw0 | (role == NW)
    cut = ((rng.random(net.n_throats) < 0.5) & nw[a] & nw[b]).astype(np.uint8)
    args = (net.throat_pores, net.pe, role, nw0.astype(np.uint8), cut, 0.0, TIE_RTOL)
    auto, reverse, forward = (_core.drainage(*args, j) for j in ("auto", "reverse", "forward"))
    assert reverse["trapping_passes"] > 2  # the first passes disagree: joins through trapped pores
    for k in ("invasion_pc", "cluster", "cluster_pc", "nw_cluster"):
        np.testing.assert_array_equal(auto[k], reverse[k], err_msg=k)
    np.testing.assert_array_equal(auto["invasion_pc"], forward["invasion_pc"])
    np.testing.assert_array_equal(auto["cluster"] >= 0, forward["cluster"] >= 0)
