"""The size study: ensembles at several box sizes, gathered against size."""

import csv
import json

import numpy as np
import pytest

import tetrapore as tp
from tetrapore.cli import main
from tetrapore.ensembles.size_study import COLUMNS
from tetrapore.packing.grain_size import NAMED

DBAR = NAMED["culligan2004"].mean_diameter


def base_case():
    return {
        "name": "rev",
        "runs": 2,
        "seed": 3,
        "packing": {"psd": "culligan2004", "porosity": 0.47, "n": 100},
        "drainage": {"sides": "open", "window_side": 1e-3},
        "output": {"p_star_grid": [0.0, 30.0, 31]},
    }


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("rev")
    return tp.size_study(base_case(), [6, 5], out=out, progress=False, workers=1)


def test_every_size_is_an_ensemble_of_its_own_box(study):
    assert [(r["size_diameters"], r["sides"]) for r in study.rows] == [
        (5.0, "open"), (5.0, "closed"), (6.0, "open"), (6.0, "closed"),
    ]  # fmt: skip
    for row in study.rows:
        ens = study.ensembles[(row["size_diameters"], row["sides"])]
        assert ens.case.drainage.sides == row["sides"]
        assert ens.case.packing.box == pytest.approx(row["size_diameters"] * DBAR, rel=1e-15)
        assert ens.case.packing.n is None
        # Sw counted in the cube that leaves one mean diameter along each wall.
        assert ens.case.drainage.window_side == pytest.approx((row["size_diameters"] - 2) * DBAR)
        # The row is the ensemble's own aggregate of its runs' summaries.
        bt = [r.summary["breakthrough_p_star"] for r in ens.runs]
        rs = [r.summary["residual_sw"] for r in ens.runs]
        assert row["runs"] == len(ens.runs) == 2
        assert row["breakthrough_p_star_mean"] == pytest.approx(np.mean(bt), rel=1e-12)
        assert row["residual_sw_std"] == pytest.approx(np.std(rs), abs=1e-15)
        assert row["spheres_mean"] == np.mean([r.summary["n_spheres"] for r in ens.runs])
        assert 0 <= row["residual_sw_mean"] <= 1
    # The same seeds give the same packings for both side conditions.
    for size in (5.0, 6.0):
        n = [[r.summary["n_spheres"] for r in study.ensembles[(size, s)].runs]
             for s in ("open", "closed")]  # fmt: skip
        assert n[0] == n[1]
    # A bigger box holds more spheres.
    assert study.rows[2]["spheres_mean"] > study.rows[0]["spheres_mean"]


def test_the_table_and_the_figure(study, tmp_path):
    with open(study.out / "size_study.csv") as f:
        rows = list(csv.DictReader(f))
    assert tuple(rows[0]) == COLUMNS
    assert [float(r["residual_sw_mean"]) for r in rows] == [
        r["residual_sw_mean"] for r in study.rows
    ]
    curves, means, spread = study.plot()
    assert len(curves.lines) == 2  # one mean curve a size (open sides)
    assert len(means.containers) == 2  # breakthrough P* of both sides (residual Sw: twin axis)
    assert len(spread.lines) >= 1 and "slope -3/2" in [ln.get_label() for ln in spread.lines]
    assert "4 ensembles" in study.summary()


def test_resume_reuses_every_run(study):
    again = tp.size_study(base_case(), [5, 6], out=study.out, progress=False, workers=1)
    assert all(e.reused == 2 for e in again.ensembles.values())
    assert again.rows == study.rows


def test_bad_studies_are_refused(tmp_path):
    with pytest.raises(ValueError, match="margin"):
        tp.size_study(base_case(), [5, 6], margin=2.5, out=tmp_path)
    with pytest.raises(ValueError, match="distinct"):
        tp.size_study(base_case(), [5, 5], out=tmp_path)
    with pytest.raises(ValueError, match="sides"):
        tp.size_study(base_case(), [5], sides=["sideways"], out=tmp_path)
    with pytest.raises(ValueError, match="positive"):
        tp.size_study(base_case(), [5, -1], out=tmp_path)
    case = base_case()
    case["packing"] = {"file": str(tmp_path / "p.txt"), "porosity": 0.4}
    with pytest.raises(tp.CaseError, match="file"):
        tp.size_study(case, [5], out=tmp_path)


def test_the_command_line(study, tmp_path, capsys):
    toml = tmp_path / "rev.toml"
    toml.write_text(
        'name = "rev"\nruns = 2\nseed = 3\n[packing]\npsd = "culligan2004"\nporosity = 0.47\n'
        'n = 100\n[drainage]\nsides = "open"\n[output]\np_star_grid = [0.0, 30.0, 31]\n'
    )
    args = [
        "rev",
        str(toml),
        "--sizes",
        "5",
        "6",
        "-o",
        str(study.out),
        "--quiet",
        "--workers",
        "1",
    ]
    assert main(args) == 0
    printed = capsys.readouterr().out
    assert "size study: 4 ensembles" in printed and "size_study.png" in printed
    assert (study.out / "size_study.pdf").is_file()
    summary = json.loads((study.out / "L5_open" / "summary.json").read_text())
    assert summary["reused_runs"] == 2
    assert main(["rev", str(toml), "--sizes", "5", "--margin", "3", "-o", str(tmp_path)]) == 1
    assert "margin" in capsys.readouterr().err


def test_a_study_without_side_walls(tmp_path):
    case = {**base_case(), "runs": 1, "packing": {"psd": "culligan2004", "porosity": 0.40,
                                                   "n": 100}}
    res = tp.size_study(case, [7], sides="periodic", out=tmp_path, progress=False, workers=1)
    (row,) = res.rows
    assert row["sides"] == "periodic" and 0 <= row["residual_sw_mean"] <= 1
    ens = res.ensembles[(7.0, "periodic")]
    assert ens.case.packing.periodic == "xy" and ens.case.drainage.sides == "open"
    packing = tp.read_packing(tmp_path / "L7_periodic" / "runs" / "run_0000" / "packing.txt")
    assert packing.periodic == (True, True, False)
    assert packing.box[1, 0] - packing.box[0, 0] == pytest.approx(7 * DBAR, rel=1e-12)


def test_periodic_sides_need_boxes_of_four_largest_diameters(tmp_path):
    with pytest.raises(ValueError, match="four largest diameters"):
        tp.size_study(base_case(), [3], sides="periodic", out=tmp_path)
