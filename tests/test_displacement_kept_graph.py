"""The drainage graph kept between the drainages of a cycle (`_kept_graph`).

A kept graph must change no result: a drainage that reuses it gives the bits
of one that builds its own, and one whose inputs differ from the kept
graph's (entry pressures, excluded pores, tie rule, network) builds its own
instead of using a graph of another problem.
"""

import threading

import numpy as np
import pytest

import tetrapore as tp
from packings import random_packing
from test_displacement_bruteforce import EXC, INT, NW, TIE_RTOL, initial_state, random_network
from test_displacement_bruteforce import roles as pore_roles
from tetrapore import _core
from tetrapore.displacement import Phase
from tetrapore.displacement._cycle import _Snapshot
from tetrapore.displacement._kept_graph import drainage_graph_kept, kept_drainage_graph


def _drain(net, pe, role, nw0=None, cut0=None, kept=None, rtol=TIE_RTOL):
    flags = [None if x is None else x.astype(np.uint8) for x in (nw0, cut0)]
    return _core.drainage(net.throat_pores, pe, role, *flags, 0.0, rtol, kept_graph=kept)


def _assert_same(a, b):
    assert a.keys() == b.keys()
    for k in a:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)


@pytest.mark.parametrize("seed", range(4))
def test_reusing_the_graph_changes_no_result(seed):
    # Primary drainage, then drainages from states with cut-off clusters and
    # snapped-off throats, all on one kept graph: each the bits of its own.
    net = random_network(40 + seed, m=600, ties=bool(seed % 2))
    role = pore_roles(net, "open").astype(np.uint8)
    kept = _core.KeptDrainageGraph()
    assert kept.nbytes == 0
    _assert_same(_drain(net, net.pe, role, kept=kept), _drain(net, net.pe, role))
    held = kept.nbytes
    assert held > 0
    rng = np.random.default_rng(seed)
    a, b = net.throat_pores.T
    for k in range(3):
        nw0 = initial_state(net, 10 * seed + k, role)
        nw = nw0 | (role == NW)
        cut0 = (rng.random(net.n_throats) < 0.5) & nw[a] & nw[b] if k != 1 else None
        own = _drain(net, net.pe, role, nw0, cut0)
        _assert_same(_drain(net, net.pe, role, nw0, cut0, kept), own)
        assert kept.nbytes == held


def test_a_graph_of_other_inputs_is_not_used():
    # Each change of an input of the graph gives another answer; a drainage
    # handed the graph kept from the first must give its own answer.
    net = random_network(7, m=600)
    role = pore_roles(net, "open").astype(np.uint8)
    excluded = role.copy()
    excluded[np.flatnonzero(role == INT)[::7]] = EXC
    pe2 = net.pe.copy()
    pe2[::3] *= 1.7
    other = random_network(8, m=600)
    cases = [
        (net, pe2, role, TIE_RTOL),
        (net, net.pe, excluded, TIE_RTOL),
        (net, net.pe, role, 9e-4),  # neighbouring thresholds merge into levels
        (other, other.pe, pore_roles(other, "open").astype(np.uint8), TIE_RTOL),
    ]
    base = _drain(net, net.pe, role)
    for case_net, pe, r, rtol in cases:
        kept = _core.KeptDrainageGraph()
        _drain(net, net.pe, role, kept=kept)
        own = _drain(case_net, pe, r, rtol=rtol)
        assert not np.array_equal(own["invasion_pc"], base["invasion_pc"])
        _assert_same(_drain(case_net, pe, r, kept=kept, rtol=rtol), own)


def test_the_context_keeps_one_graph_per_thread_and_ends():
    assert kept_drainage_graph() is None
    seen = []
    with drainage_graph_kept():
        kept = kept_drainage_graph()
        assert kept is not None
        worker = threading.Thread(target=lambda: seen.append(kept_drainage_graph()))
        worker.start()
        worker.join()
        with drainage_graph_kept():
            assert kept_drainage_graph() is not kept
        assert kept_drainage_graph() is kept
    assert seen == [None] and kept_drainage_graph() is None
    with drainage_graph_kept(False):  # a cycle without a later drainage keeps none
        assert kept_drainage_graph() is None


def test_a_cycles_secondary_drainage_is_the_drainage_run_alone():
    # The cycle keeps the primary drainage's graph for the secondary one: its
    # secondary branch is the drainage from the end of the imbibition, run
    # outside any cycle with a graph of its own.
    net = tp.PoreNetwork.from_packing(
        random_packing(400, np.random.default_rng(3), side=4e-3, overlap=1.04)
    )
    primary = tp.drainage(net)
    pmax = float(primary.pc[-1])
    cyc = tp.cycle(net, [pmax, 0.0, pmax])
    imb = cyc.branches[1].result
    start = _Snapshot(imb.state_at(0.0), imb.trapped, imb.trapped_nw, imb.cut_at(0.0))
    alone = tp.drainage(net, initial=start)
    sec = cyc.branches[2].result
    assert (sec.initial_state == Phase.TRAPPED_NON_WETTING).any()
    for name in ("state", "invasion_pc", "pc", "sw", "initial_state"):
        np.testing.assert_array_equal(getattr(sec, name), getattr(alone, name), err_msg=name)
    np.testing.assert_array_equal(sec.trapped.pore_cluster, alone.trapped.pore_cluster)
    np.testing.assert_array_equal(cyc.branches[0].result.state, primary.state)
