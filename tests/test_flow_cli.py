"""`tetrapore flow PACKING`: the permeability on the command line."""

import re

import pytest

import tetrapore as tp
from tetrapore.cli import main


@pytest.fixture(scope="module")
def packing_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("flow") / "pack.txt"
    tp.generate_packing(
        "culligan2004", 0.45, n=150, seed=5, start_friction=0.15, progress=False
    ).save(path)
    return path


def test_flow_prints_the_permeability_of_the_front(packing_file, tmp_path, capsys):
    assert main(["flow", str(packing_file), "--axis", "y", "--vtk", str(tmp_path / "f")]) == 0
    out = capsys.readouterr().out
    k = float(re.search(r"k = (\S+) m\^2", out).group(1))
    net = tp.PoreNetwork.from_packing(tp.read_packing(packing_file))
    assert k == pytest.approx(tp.permeability(net, "y").k, rel=1e-5)
    assert (tmp_path / "f.vtm").exists() and (tmp_path / "f_pores.vtu").exists()


def test_all_axes(packing_file, capsys):
    assert main(["flow", str(packing_file), "--axis", "all", "--length", "centroid"]) == 0
    out = capsys.readouterr().out
    assert re.findall(r"flow along (\w):", out) == ["x", "y", "z"]
    assert out.count("length centroid") == 3


@pytest.mark.parametrize(
    "args, message",
    [
        (["--mu", "0"], "--mu must be > 0"),
        (["--delta-p", "0"], "--delta-p must be nonzero"),
        (["--relperm", "kr.csv", "--axis", "all"], "--relperm needs one flow axis"),
        (["--relperm", "/no/such/folder/kr.csv"], "folder of --relperm"),
        (["--relperm", "kr.csv", "--points", "1"], "--points must be an integer >= 2"),
    ],
)
def test_bad_values_are_one_line_errors(packing_file, capsys, args, message):
    assert main(["flow", str(packing_file), *args]) == 1
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1


def test_relperm_curve_is_written(packing_file, tmp_path, capsys):
    out = tmp_path / "kr.csv"
    assert main(["flow", str(packing_file), "--relperm", str(out), "--points", "6"]) == 0
    assert "relative permeability along z" in capsys.readouterr().out
    rows = out.read_text().splitlines()
    assert rows[0] == "branch,direction,pc_pa,sw,kr_w,kr_nw" and 3 <= len(rows) <= 7
    first = rows[1].split(",")
    assert float(first[3]) == 1.0 and float(first[4]) == pytest.approx(1.0, abs=1e-9)
