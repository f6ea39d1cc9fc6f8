"""Steady single-phase flow on a real network: conservation, linearity, invariance."""

import numpy as np
import pytest

import tetrapore as tp
from tetrapore.flow import pressure_system, throat_conductances


@pytest.fixture(scope="module")
def packing():
    return tp.generate_packing(
        "culligan2004", 0.45, n=300, seed=7, start_friction=0.15, progress=False
    )


@pytest.fixture(scope="module")
def net(packing):
    return tp.PoreNetwork.from_packing(packing)


@pytest.fixture(scope="module")
def flow(net):
    return tp.permeability(net, "z", delta_p=1000.0)


def _net_inflow(net, flux):
    tp_ = net.throat_pores
    return np.bincount(tp_[:, 1], flux, minlength=net.n_pores) - np.bincount(
        tp_[:, 0], flux, minlength=net.n_pores
    )


def _moved(packing, centres, box):
    return tp.Packing(centres, packing.radii, box)


def test_every_pore_conserves_mass(net, flow):
    into = _net_inflow(net, flow.throat_flux)
    inner = ~(flow.inlet | flow.outlet)
    assert np.abs(into[inner]).max() <= 1e-10 * abs(flow.flow_rate)
    assert flow.flow_rate > 0


def test_inflow_equals_outflow_and_k_follows_darcy(net, flow):
    into = _net_inflow(net, flow.throat_flux)
    q_in, q_out = -into[flow.inlet].sum(), into[flow.outlet].sum()
    assert q_in == pytest.approx(q_out, rel=1e-10)
    assert flow.flow_rate == pytest.approx(q_in, rel=1e-12)
    box = net.box
    area = (box[1, 0] - box[0, 0]) * (box[1, 1] - box[0, 1])
    length = box[1, 2] - box[0, 2]
    assert flow.k == pytest.approx(1e-3 * q_in * length / (area * 1000.0), rel=1e-12)
    assert flow.darcy_velocity == pytest.approx(q_in / area, rel=1e-12)
    assert flow.k_darcy == pytest.approx(flow.k / 9.869233e-13, rel=1e-12)


def test_pressures_lie_between_the_wall_pressures(flow):
    p = flow.pore_pressure[np.isfinite(flow.pore_pressure)]
    assert p.min() >= -1e-9 and p.max() <= 1000.0 * (1 + 1e-12)
    assert np.all(flow.pore_pressure[flow.inlet] == 1000.0)
    assert np.all(flow.pore_pressure[flow.outlet] == 0.0)


def test_flux_is_linear_in_the_pressure_drop(net, flow):
    triple = tp.permeability(net, "z", delta_p=3000.0, conductances=flow.conductances)
    scale = np.abs(flow.throat_flux).max()
    np.testing.assert_allclose(triple.throat_flux, 3 * flow.throat_flux, atol=1e-9 * scale)
    assert triple.k == pytest.approx(flow.k, rel=1e-9)


def test_k_does_not_depend_on_the_sign_of_the_drop_or_on_mu(net, flow):
    back = tp.permeability(net, "z", delta_p=-1000.0, mu=2.5e-2)
    assert back.flow_rate < 0
    assert back.k == pytest.approx(flow.k, rel=1e-9)


def test_matrix_is_symmetric(net, flow):
    fixed = np.full(net.n_pores, np.nan)
    fixed[flow.inlet], fixed[flow.outlet] = 1.0, 0.0
    a, _, _ = pressure_system(net.n_pores, net.throat_pores, flow.conductances.conductance, fixed)
    assert (a - a.T).count_nonzero() == 0


@pytest.mark.parametrize("solver", ["direct", "cg"])
def test_solvers_agree(net, flow, solver):
    other = tp.permeability(net, "z", delta_p=1000.0, solver=solver)
    assert other.k == pytest.approx(flow.k, rel=1e-9)
    assert other.solver.solver == solver


def test_deterministic(net, flow):
    again = tp.permeability(net, "z", delta_p=1000.0)
    np.testing.assert_array_equal(again.pore_pressure, flow.pore_pressure)
    assert again.k == flow.k


@pytest.mark.parametrize("scale", [1e-3, 1e3])
def test_k_scales_with_the_square_of_the_length_unit(packing, flow, scale):
    scaled = tp.Packing(packing.centres * scale, packing.radii * scale, packing.box * scale)
    k = tp.permeability(tp.PoreNetwork.from_packing(scaled), "z").k
    assert k == pytest.approx(flow.k * scale**2, rel=1e-9)


def test_k_does_not_depend_on_sphere_order(packing, flow, rng):
    order = rng.permutation(packing.n)
    shuffled = tp.Packing(packing.centres[order], packing.radii[order], packing.box)
    assert tp.permeability(tp.PoreNetwork.from_packing(shuffled), "z").k == pytest.approx(
        flow.k, rel=1e-9
    )


@pytest.mark.parametrize("axis", [0, 2])
def test_k_does_not_depend_on_mirroring_or_translation(packing, flow, axis):
    box = packing.box
    c = packing.centres.copy()
    c[:, axis] = box[0, axis] + box[1, axis] - c[:, axis]
    shift = np.array([0.3, -0.7, 1.1])
    moved = tp.Packing(c + shift, packing.radii, box + shift)
    assert tp.permeability(tp.PoreNetwork.from_packing(moved), "z").k == pytest.approx(
        flow.k, rel=1e-9
    )


def test_axis_names_follow_the_coordinates(packing, net):
    """Swapping x and z in the packing swaps k_x and k_z."""
    swap = [2, 1, 0]
    swapped = tp.Packing(packing.centres[:, swap], packing.radii, packing.box[:, swap])
    other = tp.PoreNetwork.from_packing(swapped)
    assert tp.permeability(other, "x").k == pytest.approx(tp.permeability(net, "z").k, rel=1e-9)


def test_vtk_fields_and_summary(net, flow, tmp_path):
    meshio = pytest.importorskip("meshio")
    paths = flow.write_vtk(tmp_path / "flow")
    mesh = meshio.read(paths["pores"])
    ids = np.concatenate(mesh.cell_data["pore_id"])
    pressure = np.concatenate(mesh.cell_data["pressure"])
    np.testing.assert_array_equal(pressure, flow.pore_pressure[ids])
    roles = np.concatenate(mesh.cell_data["flow_role"])
    np.testing.assert_array_equal(roles == 1, flow.inlet[ids])
    np.testing.assert_array_equal(roles == 2, flow.outlet[ids])
    text = flow.summary()
    assert f"k = {flow.k:.6g} m^2 = {flow.k_darcy:.6g} D" in text


def test_conductance_terms(net, flow):
    c = flow.conductances
    assert np.all(c.length > 0) and np.all(c.hydraulic_radius >= 0)
    open_ = net.throat_area > 0
    assert np.all(c.conductance[open_] > 0)
    np.testing.assert_allclose(
        c.conductance, c.fluid_area * c.hydraulic_radius**2 / (2e-3 * c.length), rtol=1e-15
    )


def test_free_slip_walls_raise_k_and_options_are_checked(net, flow):
    free = tp.permeability(net, "z", delta_p=1000.0, walls="free-slip")
    assert free.k > flow.k
    cen = tp.permeability(net, "z", length="centroid")
    assert cen.k > 0
    for kwargs, match in [
        ({"axis": "w"}, "axis='w'"),
        ({"mu": 0.0}, "mu"),
        ({"delta_p": 0.0}, "delta_p"),
        ({"length": "euclid"}, "length='euclid'"),
        ({"walls": "slip"}, "walls='slip'"),
        ({"solver": "lu"}, "solver='lu'"),
        ({"tol": 0.0}, "tol"),
        (
            {
                "conductances": throat_conductances(net).__class__(
                    *([np.zeros(2)] * 6), 1e-3, "dual", "no-slip"
                )
            },
            "pass the conductances of this network",
        ),
    ]:
        with pytest.raises(ValueError, match=match):
            tp.permeability(net, **kwargs)


def test_a_packing_is_not_a_network(packing):
    with pytest.raises(TypeError, match=r"PoreNetwork\.from_packing"):
        tp.permeability(packing)
    with pytest.raises(TypeError, match=r"needs a tetrapore\.PoreNetwork"):
        throat_conductances(None)


def test_lattice_dual_lengths_vanish_and_centroid_lengths_work():
    """Co-spherical spheres share dual centres: the model's length is 0 there."""
    net = tp.PoreNetwork.from_packing(tp.simple_cubic_packing(4, radius=1e-3))
    with pytest.raises(ValueError, match="length='centroid'"):
        tp.permeability(net, "z")
    # The split of each cube into tetrahedra is arbitrary, so k_x, k_y, k_z differ
    # (docs/model.md); each flow still conserves mass.
    for axis in "xyz":
        res = tp.permeability(net, axis, length="centroid")
        assert res.k > 0 and res.mass_balance <= 1e-10
