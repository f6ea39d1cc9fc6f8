"""Periodic packings from the generator: no walls along the periodic axes."""

import numpy as np
import pytest

import tetrapore as tp


@pytest.fixture(scope="module")
def fully_periodic():
    return tp.generate_packing(
        "culligan2004", 0.37, n=600, seed=3, periodic=True, progress=False
    )


def test_a_static_periodic_packing_at_the_target(fully_periodic):
    p = fully_periodic
    report = p.metadata["dem"]
    assert p.periodic == (True, True, True)
    assert report["status"] == "reached"
    assert report["unbalanced_force_ratio"] < 1e-3
    assert 0.37 - 1e-9 <= report["porosity_box"] <= 0.37 + 0.002 + 1e-9
    # No walls: the window is the whole box, and its porosity (by quadrature,
    # the copies across the faces counted) is the box porosity.
    assert report["window"] == p.box.tolist()
    assert report["porosity_window"] == pytest.approx(report["porosity_box"], abs=1e-3)
    # Contacts across the faces: pairs that overlap only at their nearest images.
    c, length = p.centres, p.box[1] - p.box[0]
    i, j = p.overlapping_pairs.T
    assert (np.abs(c[i] - c[j]) > length / 2).any()


def test_periodic_generation_is_deterministic_across_threads():
    a = tp.generate_packing("culligan2004", 0.38, n=600, seed=9, periodic="xy",
                            threads=1, progress=False)
    b = tp.generate_packing("culligan2004", 0.38, n=600, seed=9, periodic="xy",
                            threads=2, progress=False)
    np.testing.assert_array_equal(a.centres, b.centres)
    np.testing.assert_array_equal(a.box, b.box)


def test_periodic_sides_keep_the_walls_of_the_other_axis():
    p = tp.generate_packing("culligan2004", 0.40, n=600, seed=2, periodic="xy", progress=False)
    assert p.periodic == (True, True, False)
    # Spheres cross the periodic faces (allowed) but not the z walls (checked
    # by Packing), and the window is inset along z only.
    low, high = p.centres - p.radii[:, None], p.centres + p.radii[:, None]
    assert ((low[:, :2] < p.box[0, :2]) | (high[:, :2] > p.box[1, :2])).any()
    win = np.array(p.metadata["dem"]["window"])
    np.testing.assert_array_equal(win[:, :2], p.box[:, :2])
    assert win[0, 2] > p.box[0, 2] and win[1, 2] < p.box[1, 2]
    net = tp.PoreNetwork.from_packing(p)
    assert abs(net.pore_region_volume.sum() - p.box_volume) <= 1e-9 * p.box_volume
    assert 0 < tp.drainage(net).residual_sw < 1


def test_refd_periodic():
    p = tp.generate_packing("culligan2004", 0.40, n=600, seed=4, periodic=True,
                            method="refd", progress=False)
    assert p.metadata["dem"]["status"] == "reached"
    assert p.metadata["dem"]["unbalanced_force_ratio"] < 1e-3


def test_a_periodic_box_too_small_is_refused():
    with pytest.raises(ValueError, match="four largest diameters"):
        tp.generate_packing("culligan2004", 0.40, n=20, periodic=True, progress=False)


def test_periodic_packings_from_the_command_line(tmp_path, capsys):
    from tetrapore.cli import main

    pack = tmp_path / "pack.txt"
    args = ["pack", "--porosity", "0.40", "--n", "600", "--seed", "5", "--periodic", "xy"]
    assert main([*args, "--quiet", "-o", str(pack)]) == 0
    p = tp.read_packing(pack)
    assert p.periodic == (True, True, False)
    api = tp.generate_packing("culligan2004", 0.40, n=600, seed=5, periodic="xy", progress=False)
    np.testing.assert_array_equal(p.centres, api.centres)
    assert main(["network", str(pack)]) == 0
    assert "periodic along xy" in capsys.readouterr().out
    assert main(["drain", str(pack), "--continuous", "-o", str(tmp_path / "drain")]) == 0


def test_case_files_take_periodic_sides():
    from tetrapore.case import Case, CaseError

    base = {"packing": {"n": 600, "porosity": 0.40}, "drainage": {"sides": "open"}}
    case = Case.from_dict({**base, "packing": {**base["packing"], "periodic": "xy"}})
    assert case.packing.periodic == "xy"
    assert Case.from_dict(case.to_dict()).packing.periodic == "xy"
    with pytest.raises(CaseError, match=r"packing\.periodic"):
        Case.from_dict({**base, "packing": {**base["packing"], "periodic": "xz"}})


def test_flow_along_all_walled_axes(tmp_path, capsys):
    from tetrapore.cli import main

    p = tp.generate_packing("culligan2004", 0.40, n=600, seed=6, periodic="xy", progress=False)
    pack = p.save(tmp_path / "p.txt")
    assert main(["flow", str(pack), "--axis", "all"]) == 0
    out = capsys.readouterr().out
    assert "flow along z" in out and "flow along x" not in out
