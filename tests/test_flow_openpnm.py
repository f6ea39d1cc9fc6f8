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
