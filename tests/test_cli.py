"""The command line end to end: pack -> network -> drain, on real data."""

import json

import meshio
import numpy as np
import pytest

import tetrapore as tp
from tetrapore.cli import COMMANDS, main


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
    capsys.readouterr()
    # The files hold what the Python API computes.
    net = tp.PoreNetwork.from_packing(packing)
    res = tp.drainage(net, sides="closed", window=[float(w) for w in window], continuous=True)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["residual_sw"] == pytest.approx(res.residual_sw, rel=1e-12)
    assert summary["n_pores"] == net.n_pores
    curve = np.loadtxt(out / "curve.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(curve[:, 2], res.sw, rtol=1e-12)
    pores = meshio.read(out / "drainage_pores.vtu")
    assert sum(len(b.data) for b in pores.cells) == net.n_pores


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
