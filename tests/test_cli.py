"""The command line end to end: pack -> network -> drain, on real data."""

import csv
import json
from pathlib import Path

import meshio
import numpy as np
import pytest

import tetrapore as tp
from tetrapore.cli import COMMANDS, main
from tetrapore.displacement import STATE_NAMES


def test_pack_network_drain_pipeline(tmp_path, capsys):
    pack = tmp_path / "pack.txt"
    assert (
        main(
            [
                "pack",
                "--psd",
                "culligan2004",
                "--porosity",
                "0.45",
                "--n",
                "150",
                "--seed",
                "3",
                "--quiet",
                "-o",
                str(pack),
            ]
        )
        == 0
    )
    packing = tp.read_packing(pack)
    assert packing.n == 150 and packing.metadata["seed"] == 3
    assert main(["network", str(pack), "--out", str(tmp_path / "net.npz")]) == 0
    assert main(["network", str(pack), "--out", str(tmp_path / "z.npz"), "--compress"]) == 0
    plain, packed = (tp.PoreNetwork.load(tmp_path / f) for f in ("net.npz", "z.npz"))
    np.testing.assert_array_equal(plain.throat_entry_radius, packed.throat_entry_radius)
    assert (tmp_path / "z.npz").stat().st_size < (tmp_path / "net.npz").stat().st_size
    out = tmp_path / "drain"
    window = ["0.5e-3"] * 3 + ["3e-3"] * 3
    assert (
        main(
            [
                "drain",
                str(pack),
                "--sides",
                "closed",
                "--window",
                *window,
                "--continuous",
                "--vtk",
                "-o",
                str(out),
            ]
        )
        == 0
    )
    printed = capsys.readouterr().out
    # The files hold what the Python API computes.
    net = tp.PoreNetwork.from_packing(packing)
    res = tp.drainage(net, sides="closed", window=[float(w) for w in window], continuous=True)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["residual_sw"] == pytest.approx(res.residual_sw, rel=1e-12)
    assert summary["n_pores"] == net.n_pores
    assert summary["phase_codes"] == {str(k): v for k, v in STATE_NAMES.items()}
    curve = np.loadtxt(out / "curve.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(curve[:, 2], res.sw, rtol=1e-12)
    pores = meshio.read(out / "drainage_pores.vtu")
    assert sum(len(b.data) for b in pores.cells) == net.n_pores
    # drain lists every file it wrote, and wrote nothing else.
    listed = printed.split("wrote:\n", 1)[1].split()
    assert sorted(listed) == sorted(str(p) for p in out.iterdir())
    assert {Path(p).name for p in listed} >= {"pores.npz", "clusters.csv", "result.npz"}
    _check_per_pore_outputs(out, res, net, pores)


def _check_per_pore_outputs(out, res, net, pores_vtu):
    """pores.npz holds per-pore arrays and the phase names; clusters have their own
    file; a never-drained pore is +inf in every output."""
    with np.load(out / "pores.npz") as z:
        arrays = {k: z[k] for k in z.files}
    assert list(arrays.pop("phase_codes")) == list(STATE_NAMES.values())
    assert all(a.shape == (net.n_pores,) for a in arrays.values())
    never = ~np.isfinite(res.invasion_pc)
    assert never.any() and np.isposinf(res.invasion_pc[never]).all()
    frame = res.to_dataframe(pores=True)
    vtu = np.concatenate(pores_vtu.cell_data["invasion_pc"])
    pore_id = np.concatenate(pores_vtu.cell_data["pore_id"])
    loaded = tp.DrainageResult.load(out / "result.npz")
    for inv in (arrays["invasion_pc"], frame["invasion_pc"].to_numpy(), loaded.invasion_pc):
        assert np.array_equal(inv, res.invasion_pc)
    assert np.array_equal(vtu, res.invasion_pc[pore_id])
    assert np.array_equal(arrays["state"], res.state)
    assert np.array_equal(arrays["cluster"], res.trapped.pore_cluster)
    with open(out / "clusters.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(res.trapped)
    assert [float(r["pc_trap_pa"]) for r in rows] == list(res.trapped.pc_trap)
    assert [int(r["n_pores"]) for r in rows] == list(res.trapped.n_pores)


@pytest.mark.parametrize(("axis", "inlet"), [("x", "low"), ("y", "high")])
def test_drain_axis_and_inlet_reach_the_drainage(tmp_path, capsys, axis, inlet):
    packing = tp.simple_cubic_packing(4, radius=1e-4)
    pack = packing.save(tmp_path / "sc.txt")
    out = tmp_path / "o"
    assert main(["drain", str(pack), "--axis", axis, "--inlet", inlet, "-o", str(out)]) == 0
    assert f"inlet {axis}-{inlet}" in capsys.readouterr().out
    res = tp.drainage(tp.PoreNetwork.from_packing(packing), axis=axis, inlet=inlet)
    loaded = tp.DrainageResult.load(out / "result.npz")
    assert loaded.axis == "xyz".index(axis) and loaded.inlet == inlet
    assert np.array_equal(loaded.state, res.state)
    assert np.array_equal(loaded.invasion_pc, res.invasion_pc)
    summary = json.loads((out / "summary.json").read_text())
    assert (summary["axis"], summary["inlet"]) == (axis, inlet)


def test_cycle_writes_what_the_api_computes(tmp_path, capsys):
    packing = tp.generate_packing("culligan2004", 0.45, n=200, seed=5, progress=False)
    pack = packing.save(tmp_path / "pack.txt")
    out = tmp_path / "cyc"
    args = ["cycle", str(pack), "--reversals", "30", "0", "20", "--p-star", "--no-films"]
    assert main([*args, "--vtk", "-o", str(out)]) == 0
    assert "capillary cycle: 3 branches" in capsys.readouterr().out
    net = tp.PoreNetwork.from_packing(tp.read_packing(pack))
    scale = 0.0728 / net.mean_diameter
    ref = tp.cycle(net, [30 * scale, 0.0, 20 * scale], films=False)
    with open(out / "cycle.csv") as f:
        rows = list(csv.DictReader(f))
    assert [int(r["branch"]) for r in rows] == [k for k, b in enumerate(ref.branches) for _ in b.pc]
    sw = np.concatenate([b.sw for b in ref.branches])
    assert [float(r["sw"]) for r in rows] == sw.tolist()
    summary = json.loads((out / "summary.json").read_text())
    assert summary["residual_nw"] == ref.residual_nw and summary["films"] is False
    assert summary["snap_off"] == "off"
    assert [b["direction"] for b in summary["branches"]] == ["drainage", "imbibition", "drainage"]
    # The state at every reversal, both trapped phases among the codes.
    for k, b in enumerate(ref.branches):
        mesh = meshio.read(out / f"branch_{k}_pores.vtu")
        cells = {n: np.concatenate(v) for n, v in mesh.cell_data.items()}
        phase = cells["phase"][np.argsort(cells["pore_id"])]
        np.testing.assert_array_equal(phase, b.state_at(b.pc_end))
    ends = np.concatenate([b.state_at(b.pc_end) for b in ref.branches])
    assert (ends == tp.Phase.TRAPPED_WETTING).any() and (ends == tp.Phase.TRAPPED_NON_WETTING).any()
    # Stepped: 4 steps a branch, 5 equilibria each, as the API gives them.
    assert main([*args, "--steps", "4", "-o", str(tmp_path / "steps")]) == 0
    with open(tmp_path / "steps" / "cycle.csv") as f:
        rows = list(csv.DictReader(f))
    ref4 = tp.cycle(net, [30 * scale, 0.0, 20 * scale], films=False, steps=4)
    assert [float(r["sw"]) for r in rows] == np.concatenate([b.sw for b in ref4.branches]).tolist()
    assert len(rows) == 15
    # Reversals that do not alternate, or snap-off without films, end with a message.
    assert main([*args, "--steps", "0", "-o", str(out)]) == 1
    assert "--steps must be an integer >= 1" in capsys.readouterr().err
    assert main(["cycle", str(pack), "--reversals", "30", "40", "-o", str(out)]) == 1
    assert "must be below" in capsys.readouterr().err
    assert main([*args, "--snap-off", "rings", "-o", str(out)]) == 1
    assert "needs films=True" in capsys.readouterr().err


def test_every_command_has_help(capsys):
    for name in COMMANDS:
        with pytest.raises(SystemExit) as exc:
            main([name, "--help"])
        assert exc.value.code == 0
        assert "usage: tetrapore " + name in capsys.readouterr().out


def test_unknown_option_is_an_error(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["network", "x.txt", "--colour", "red"])
    assert exc.value.code == 2
    assert "unrecognized arguments: --colour" in capsys.readouterr().err
