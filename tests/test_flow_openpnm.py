"""The exported network in the real OpenPNM: its StokesFlow gives tetrapore's flow."""

import numpy as np
import pytest

import tetrapore as tp

op = pytest.importorskip("openpnm")


@pytest.fixture(scope="module")
def net():
    p = tp.generate_packing(
        "culligan2004", 0.45, n=200, seed=21, start_friction=0.15, progress=False
    )
    return tp.PoreNetwork.from_packing(p)


def test_arrays_and_labels(net):
    pn = net.to_openpnm(axis="x")
    np.testing.assert_array_equal(pn["throat.conns"], net.throat_pores)
    np.testing.assert_array_equal(pn["pore.coords"], net.pore_centroid)
    np.testing.assert_array_equal(pn["pore.volume"], net.pore_void_volume)
    np.testing.assert_array_equal(pn["pore.inlet"], net.touches("xmin"))
    np.testing.assert_array_equal(pn["pore.outlet"], net.touches("xmax"))
    np.testing.assert_array_equal(pn["throat.entry_pressure"], net.entry_pressure())
    assert pn.Np == net.n_pores and pn.Nt == net.n_throats


@pytest.mark.parametrize("axis", ["x", "z"])
def test_openpnm_stokes_flow_gives_the_same_total_flow(net, axis):
    ours = tp.permeability(net, axis, delta_p=100.0, solver="direct")
    pn = net.to_openpnm(axis=axis, conductances=ours.conductances)
    phase = op.phase.Phase(network=pn)
    phase["throat.hydraulic_conductance"] = pn["throat.hydraulic_conductance"]
    flow = op.algorithms.StokesFlow(network=pn, phase=phase)
    flow.set_value_BC(pores=pn.pores("inlet"), values=100.0)
    flow.set_value_BC(pores=pn.pores("outlet"), values=0.0)
    flow.run()
    q = float(flow.rate(pores=pn.pores("inlet"))[0])
    assert q == pytest.approx(ours.flow_rate, rel=1e-8)


class _DistinctThresholds:
    """The network with its entry pressures made distinct: each raised by 1e-7 x its
    rank / T of itself, which keeps their order and splits the ties of the gap rule."""

    def __init__(self, net):
        self._net = net
        e = net.entry_pressure()
        order = np.argsort(e, kind="stable")
        self.entry = e.copy()
        self.entry[order] = e[order] * (1 + 1e-7 * np.arange(len(e)) / len(e))

    def __getattr__(self, name):
        return getattr(self._net, name)

    def entry_pressure(self, sigma=0.0728, theta=0.0):
        return self.entry


# OpenPNM 3.6's incidence matrix imports from a SciPy namespace that SciPy deprecates.
@pytest.mark.filterwarnings("ignore:Please import `coo_matrix`:DeprecationWarning")
def test_openpnm_invasion_percolation_gives_the_same_invasion(net):
    # Like with like: OpenPNM's IP invades throats one at a time from the inlet pores
    # (tetrapore's non-wetting reservoir, the top) in order of entry pressure, with no
    # trapping; trapping is applied afterwards (reverse union-find from the outlet pores).
    # tetrapore's drainage never invades its wetting-reservoir pores (the bottom), so
    # OpenPNM gets their throats above every other threshold: the front cannot pass
    # through them before the rest is invaded. A pore's drainage Pc is then the running
    # maximum of the entry pressures along IP's throat sequence up to its invasion.
    distinct = _DistinctThresholds(net)
    finite = np.isfinite(distinct.entry)
    assert len(np.unique(distinct.entry[finite])) == finite.sum()
    ours = tp.drainage(distinct, tie_rtol=0.0)
    top, bottom = net.touches("zmax"), net.touches("zmin")
    a, b = net.throat_pores.T
    last = 10.0 * distinct.entry[finite].max()
    entry = np.where(finite, distinct.entry, 10.0 * last)
    to_bottom = bottom[a] | bottom[b]
    entry[to_bottom] = np.maximum(entry[to_bottom], last)

    pn = net.to_openpnm(axis="z")
    phase = op.phase.Phase(network=pn)
    phase["throat.entry_pressure"] = entry
    ip = op.algorithms.InvasionPercolation(network=pn, phase=phase)
    ip.set_inlet_BC(pores=np.flatnonzero(top))
    ip.run()
    throat_seq = ip["throat.invasion_sequence"].astype(int)
    pore_seq = ip["pore.invasion_sequence"].astype(int).copy()
    running = np.zeros(throat_seq.max() + 1)
    running[throat_seq] = entry
    pc_ip = np.maximum.accumulate(running)[pore_seq]
    ip.set_outlet_BC(pores=np.flatnonzero(bottom))
    ip.apply_trapping()

    inner = ~(top | bottom)
    assert (pc_ip[inner] < last).all()  # every inner pore reached before the bottom's throats
    trapped = ours.state == tp.Phase.TRAPPED_WETTING
    np.testing.assert_array_equal(ip["pore.trapped"][inner], trapped[inner])
    drained = inner & ~trapped
    assert drained.sum() > 0.5 * inner.sum() and trapped[inner].sum() > 10
    np.testing.assert_array_equal(pc_ip[drained], ours.invasion_pc[drained])
    # The invasion order: IP's pore sequence sorts tetrapore's drainage pressures.
    by_ip = np.argsort(pore_seq[drained], kind="stable")
    assert (np.diff(ours.invasion_pc[drained][by_ip]) >= 0).all()


def test_from_openpnm_gives_back_the_same_drainage(net):
    back = tp.network.from_openpnm(net.to_openpnm())
    assert back.n_pores == net.n_pores and back.n_throats == net.n_throats
    np.testing.assert_array_equal(back.pore_walls, net.pore_walls)
    np.testing.assert_array_equal(back.entry_pressure(0.0728, net.theta), net.entry_pressure())
    np.testing.assert_allclose(back.entry_pressure(0.03), net.entry_pressure(0.03), rtol=1e-15)
    ours, theirs = tp.drainage(net), tp.drainage(back)
    np.testing.assert_array_equal(theirs.invasion_pc, ours.invasion_pc)
    np.testing.assert_array_equal(theirs.state, ours.state)
    np.testing.assert_array_equal(theirs.sw, ours.sw)
    with pytest.raises(ValueError, match="contact angle"):
        back.entry_pressure(0.0728, 0.3)


def test_from_openpnm_checks_its_arrays(net):
    pn = net.to_openpnm()
    pn["throat.entry_pressure"] = -pn["throat.entry_pressure"]
    with pytest.raises(ValueError, match="entry_pressure"):
        tp.network.from_openpnm(pn)
    plain = op.network.Cubic([3, 3, 3], spacing=1e-4)
    with pytest.raises(ValueError, match=r"tetrapore\.sigma"):
        tp.network.from_openpnm(plain)
    with pytest.raises(ValueError, match=r"pore\.volume"):
        tp.network.from_openpnm(plain, sigma=0.07, theta=0.0, mean_diameter=1e-4)
