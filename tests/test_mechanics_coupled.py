"""Drainage coupled with the DEM (issue 11 part 3): tetrapore.coupled_drainage and dem_relax."""

import csv
import json

import numpy as np
import pytest

import tetrapore as tp
from tetrapore import _core
from tetrapore.cli import main
from tetrapore.mechanics import coupled
from tetrapore.mechanics._carry import carry_source

SOFT = 1e6  # Pa: grains soft enough to move visibly under the capillary forces


@pytest.fixture(scope="module")
def packing():
    return tp.generate_packing("culligan2004", 0.45, n=300, seed=4, progress=False)


@pytest.fixture(scope="module")
def servo(packing):
    return tp.coupled_drainage(
        packing, 12, stiffness=SOFT, confining_stress=300.0, threads=1, progress=False
    )


@pytest.fixture(scope="module")
def frictionless(packing):
    return tp.coupled_drainage(
        packing, 4, stiffness=SOFT, friction=0.0, threads=1, progress=False
    )


def test_grains_too_stiff_to_move_give_the_uncoupled_drainage_exactly(packing):
    r = tp.coupled_drainage(packing, 12, stiffness=1e25, threads=1, progress=False)
    assert len(r) == 13 and not r.interrupted
    assert np.all(r.dem_steps == 0)  # static under every load: no DEM step at all
    for k in range(len(r)):
        assert np.array_equal(r.centres[k], r.reference_centres)
    # The network of the reference, spheres numbered as the loop ran them.
    np.testing.assert_array_equal(r.sphere_order, np.lexsort((packing.radii, *packing.centres.T)))
    uncoupled = tp.drainage(r.network_at(0), steps=12)
    np.testing.assert_array_equal(r.pc, uncoupled.pc)
    np.testing.assert_allclose(r.sw, uncoupled.sw, rtol=0, atol=1e-13)
    for pc, state in zip(r.pc, r.states, strict=True):
        np.testing.assert_array_equal(state, uncoupled.state_at(pc))
    assert r.sw[-1] < 0.3  # the steps do drain the packing


def test_event_mode_of_stiff_grains_is_the_uncoupled_continuous_drainage(packing):
    r = tp.coupled_drainage(packing, "events", stiffness=1e25, threads=1, progress=False)
    uncoupled = tp.drainage(r.network_at(0))
    jumps = np.unique(uncoupled.invasion_pc[np.isfinite(uncoupled.invasion_pc)])
    np.testing.assert_array_equal(r.pc, np.r_[0.0, jumps])  # Pc = 0, then every Haines jump
    for pc, state in zip(r.pc, r.states, strict=True):
        np.testing.assert_array_equal(state, uncoupled.state_at(pc))
    assert np.all(r.dem_steps == 0)


def test_event_mode_of_soft_grains_has_jumps_the_deformation_triggers():
    small = tp.generate_packing("culligan2004", 0.45, n=120, seed=4, progress=False)
    r = tp.coupled_drainage(small, "events", stiffness=SOFT, confining_stress=300.0,
                            threads=1, progress=False)
    step = np.diff(r.pc)
    assert np.all(step >= 0) and np.any(step == 0)  # invasions at an unchanged Pc
    # Every step drains something: Sw never rises at a constant Pc.
    assert np.all(np.diff(r.sw)[step == 0] < 0)


def _unbalanced(centres, radii, box, load, young):
    """The DEM's unbalanced force ratio from the normal contact forces alone
    (frictionless), computed independently of the kernel."""
    pairs = _core.overlapping_pairs(centres, radii, 0.0)
    i, j = pairs[:, 0], pairs[:, 1]
    d = centres[j] - centres[i]
    dist = np.linalg.norm(d, axis=1)
    delta = radii[i] + radii[j] - dist
    keep = delta > 0
    i, j, d, dist, delta = i[keep], j[keep], d[keep], dist[keep], delta[keep]
    kn = young * 2 * radii[i] * radii[j] / (radii[i] + radii[j])
    f = (kn * delta / dist)[:, None] * d  # on j, away from i
    total = np.array(load, dtype=float)
    np.add.at(total, j, f)
    np.add.at(total, i, -f)
    magnitudes = list(kn * delta)
    for a in range(3):
        for side, sign in ((0, 1.0), (1, -1.0)):
            gap = radii - np.abs(centres[:, a] - box[side, a])
            touching = gap > 0
            fw = 2 * young * radii[touching] * gap[touching]
            total[touching, a] += sign * fw
            magnitudes += list(fw)
    return np.linalg.norm(total, axis=1).mean() / np.mean(magnitudes)


def test_the_relaxed_packing_is_static_under_its_loads(frictionless, packing):
    r = frictionless
    moved = np.flatnonzero(r.dem_steps > 0)
    assert len(moved) >= 3
    for k in moved:
        ratio = _unbalanced(r.centres[k], r.radii, r.box[k], r.sphere_force[k], SOFT)
        assert ratio < coupled.UNBALANCED_TOL
        assert ratio == pytest.approx(r.unbalanced[k], rel=1e-9)
        # Without the loads the same packing is not static: they matter.
        assert _unbalanced(r.centres[k], r.radii, r.box[k], 0 * r.sphere_force[k], SOFT) > 1e-2


def test_servo_walls_balance_the_confining_stress(servo):
    r = servo
    side = r.box[:, 1] - r.box[:, 0]
    for k in range(len(r)):
        before = r.drained_geometry(k)[1]
        sb = before[1] - before[0]
        area = np.array([side[k, 1] * side[k, 2], side[k, 0] * side[k, 2], side[k, 0] * side[k, 1]])
        area_before = np.array([sb[1] * sb[2], sb[0] * sb[2], sb[0] * sb[1]])
        for a in range(3):
            w = 2 * a + 1  # the high walls move
            total = r.wall_stress[k, w] * area[a] + r.wall_fluid_stress[k, w] * area_before[a]
            target = (300.0 + r.pc[k]) * area[a]
            assert abs(total - target) <= 1e-2 * target
        np.testing.assert_array_equal(r.box[k, 0], r.reference_box[0])  # the low walls stay


def test_suction_compacts_the_packing(servo):
    r = servo
    assert r.settings["walls"] == "servo"
    np.testing.assert_array_equal(r.volumetric_strain, r.box_strain)
    assert np.all(r.box_strain[1:] < 0)
    # Saturated (chi = 1), the grains carry Pc more at every step: the packing
    # shrinks further as Pc rises.
    wet = np.flatnonzero(r.sw == 1.0)
    assert len(wet) >= 3
    assert np.all(np.diff(r.box_strain[wet]) < 0)


def test_results_do_not_depend_on_sphere_order_or_threads(packing, servo):
    perm = np.random.default_rng(1).permutation(packing.n)
    permuted = tp.Packing(packing.centres[perm], packing.radii[perm], packing.box,
                          metadata=packing.metadata)
    r = tp.coupled_drainage(
        permuted, 12, stiffness=SOFT, confining_stress=300.0, threads=2, progress=False
    )
    np.testing.assert_array_equal(r.sw, servo.sw)
    np.testing.assert_array_equal(r.box, servo.box)
    np.testing.assert_array_equal(r.centres, servo.centres[:, perm])
    np.testing.assert_array_equal(r.sphere_force, servo.sphere_force[:, perm])
    for a, b in zip(r.states, servo.states, strict=True):
        np.testing.assert_array_equal(a, b)


def test_the_state_is_carried_by_position(packing, servo):
    old = tp.PoreNetwork.from_packing(packing)
    np.testing.assert_array_equal(carry_source(old, old), np.arange(old.n_pores))
    k = int(np.argmax(servo.dem_steps))
    before = tp.PoreNetwork.from_packing(tp.Packing(*_geometry(servo, k)))
    after = tp.PoreNetwork.from_packing(servo.packing_at(k))
    source = carry_source(before, after)
    assert np.all(source >= 0)
    same = np.all(
        np.sort(before.pore_vertices[source], axis=1) == np.sort(after.pore_vertices, axis=1),
        axis=1,
    )
    assert same.mean() > 0.9  # most pores keep their grains
    # A pore made by a flip comes from the nearest (by centroid) of the old pores
    # sharing a face (three vertices) with it; if none does, from a neighbour's source.
    a, b = after.throat_pores.T
    for p in np.flatnonzero(~same):
        shared = np.isin(before.pore_vertices, after.pore_vertices[p]).sum(axis=1)
        faces = np.flatnonzero(shared == 3)
        if len(faces):
            dist = np.linalg.norm(before.pore_centroid[faces] - after.pore_centroid[p], axis=1)
            assert source[p] == faces[np.argmin(dist)]
        else:
            neighbours = np.concatenate([b[a == p], a[b == p]])
            assert source[p] in source[neighbours]


def _geometry(result, k):
    centres, box = result.drained_geometry(k)
    return centres, result.radii, box


def test_ctrl_c_keeps_the_finished_steps(packing, monkeypatch):
    calls = []
    loads = coupled.capillary_loads

    def interrupt_third(*args, **kwargs):
        calls.append(1)
        if len(calls) == 3:
            raise KeyboardInterrupt
        return loads(*args, **kwargs)

    monkeypatch.setattr(coupled, "capillary_loads", interrupt_third)
    r = tp.coupled_drainage(packing, 6, stiffness=SOFT, threads=1, progress=False)
    assert r.interrupted and len(r) == 2
    assert r.centres.shape == (2, packing.n, 3) and len(r.states) == 2
    assert "interrupted" in r.summary()


def test_outputs_csv_and_vtk_series(servo, tmp_path):
    meshio = pytest.importorskip("meshio")
    servo.to_csv(tmp_path / "c.csv")
    with open(tmp_path / "c.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(servo)
    np.testing.assert_array_equal([float(r["pc_pa"]) for r in rows], servo.pc)
    np.testing.assert_array_equal([float(r["volumetric_strain_box"]) for r in rows],
                                  servo.box_strain)
    pvd = servo.to_vtk(tmp_path / "vtk")
    text = pvd.read_text()
    assert text.count("<DataSet") == len(servo)
    k = 5
    spheres = meshio.read(tmp_path / "vtk" / f"step_{k:04d}_spheres.vtu")
    ids = spheres.point_data["sphere_id"].astype(int)  # the caller's index of each sphere
    np.testing.assert_array_equal(np.sort(ids), np.arange(len(servo.radii)))
    np.testing.assert_allclose(spheres.points, servo.drained_geometry(k)[0][ids])
    np.testing.assert_allclose(spheres.point_data["capillary_force"], servo.sphere_force[k][ids])
    np.testing.assert_allclose(
        spheres.point_data["displacement"], (servo.centres[k] - servo.drained_geometry(k)[0])[ids]
    )
    pores = meshio.read(tmp_path / "vtk" / f"step_{k:04d}_pores.vtu")
    phase = np.concatenate(pores.cell_data["phase"])
    pore_id = np.concatenate(pores.cell_data["pore_id"])
    np.testing.assert_array_equal(np.sort(pore_id), np.arange(len(servo.states[k])))
    np.testing.assert_array_equal(phase, servo.states[k][pore_id])
    assert servo.network_at(k).n_pores == len(servo.states[k])
    assert "servo walls" in servo.summary()


def test_command_line_writes_what_the_api_computes(packing, servo, tmp_path, capsys):
    path = packing.save(tmp_path / "p.txt")
    rc = main(["couple", str(path), "--pc-steps", "12", "--stiffness", str(SOFT),
               "--confining-stress", "300", "--threads", "1", "-o", str(tmp_path / "out")])
    assert rc == 0
    assert "coupled drainage" in capsys.readouterr().out
    with open(tmp_path / "out" / "coupled.csv") as f:
        rows = list(csv.DictReader(f))
    # The file holds the fixture's packing exactly: the same run.
    np.testing.assert_array_equal([float(r["sw"]) for r in rows], servo.sw)
    np.testing.assert_array_equal([float(r["volumetric_strain_box"]) for r in rows],
                                  servo.box_strain)
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["steps"] == 13 and summary["volumetric_strain_measure"] == "box"
    assert (tmp_path / "out" / "vtk" / "coupled.pvd").exists()


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"pc_steps": 0}, "pc_steps must be a number of steps >= 1"),
        ({"pc_steps": [0.0, 200.0, 100.0]}, "strictly increasing"),
        ({"pc_steps": [-5.0, 10.0]}, ">= 0 Pa"),
        ({"pc_steps": []}, "empty"),
        ({"pc_steps": "many"}, "number of steps, capillary pressures"),
        ({"stiffness": 0.0}, "stiffness"),
        ({"friction": -0.1}, "friction"),
        ({"confining_stress": 0.0}, "confining_stress"),
        ({"confining_stress": 100.0, "stiffness": 1e25}, "round-off of wall positions"),
        ({"unbalanced_tol": 1.5}, "unbalanced_tol must be in"),
        ({"max_dem_steps": 0}, "max_dem_steps"),
        ({"theta": 2.0}, "radians"),
        ({"sides": "half"}, "sides"),
        ({"threads": -1}, "threads"),
    ],
)
def test_bad_options_are_errors(packing, kwargs, match):
    with pytest.raises(ValueError, match=match):
        tp.coupled_drainage(packing, **{"pc_steps": 2, "progress": False, **kwargs})


def test_a_packing_is_required():
    with pytest.raises(TypeError, match=r"tetrapore\.Packing"):
        tp.coupled_drainage(np.zeros((3, 4)), 2)


def test_a_relaxation_not_static_in_time_is_an_error(packing):
    with pytest.raises(RuntimeError, match="raise max_dem_steps"):
        tp.coupled_drainage(packing, 2, stiffness=SOFT, max_dem_steps=1, progress=False)


def test_dem_relax_keeps_a_static_packing_and_its_springs(packing):
    args = (packing.centres, packing.radii, np.ascontiguousarray(packing.box))
    zero_pairs, zero_springs = np.zeros((0, 2), np.int64), np.zeros((0, 3))
    opts = {"threads": 1}
    first = _core.dem_relax(*args, np.zeros((packing.n, 3)), np.zeros(6), zero_pairs,
                            zero_springs, False, 0.0, opts, None)
    assert first["status"] == 0 and first["unbalanced"] < 1e-3
    again = _core.dem_relax(first["centres"], packing.radii, first["box"],
                            np.zeros((packing.n, 3)), np.zeros(6), first["spring_pairs"],
                            first["springs"], False, 0.0, opts, None)
    assert again["steps"] == 0
    np.testing.assert_array_equal(again["centres"], first["centres"])
    # Only turned into the tangent planes once more: the same to round-off.
    np.testing.assert_array_equal(again["spring_pairs"], first["spring_pairs"])
    np.testing.assert_allclose(again["springs"], first["springs"], rtol=1e-12, atol=0)
    # Without its tangential springs the frictional packing is not static at once.
    cold = _core.dem_relax(first["centres"], packing.radii, first["box"],
                           np.zeros((packing.n, 3)), np.zeros(6), zero_pairs, zero_springs,
                           False, 0.0, opts, None)
    assert cold["steps"] > 0


def test_dem_relax_is_the_same_on_any_thread_count(packing, servo):
    k = int(np.argmax(servo.dem_steps))
    centres, box = servo.drained_geometry(k)
    outs = [
        _core.dem_relax(centres, servo.radii, np.ascontiguousarray(box),
                        np.ascontiguousarray(servo.sphere_force[k]), np.zeros(6),
                        np.zeros((0, 2), np.int64), np.zeros((0, 3)), True, 300.0 + servo.pc[k],
                        {"young": SOFT, "threads": threads, "parallel_min": 0}, None)
        for threads in (1, 2)
    ]
    assert outs[0]["steps"] > 0
    for key in ("centres", "box", "springs", "wall_force"):
        np.testing.assert_array_equal(outs[0][key], outs[1][key])


@pytest.mark.parametrize(
    ("option", "value", "match"),
    [
        ("--stiffness", "0", "--stiffness must be > 0"),
        ("--confining-stress", "-5", "--confining-stress must be > 0"),
        ("--pc-steps", "0", "--pc-steps must be an integer >= 1"),
        ("--friction", "-1", "--friction must be >= 0"),
    ],
)
def test_command_line_errors_are_one_line(packing, tmp_path, capsys, option, value, match):
    path = packing.save(tmp_path / "p.txt")
    rc = main(["couple", str(path), "-o", str(tmp_path / "out"), option, value])
    err = capsys.readouterr().err
    assert rc == 1 and match in err and err.count("\n") == 1
    assert not (tmp_path / "out").exists()
