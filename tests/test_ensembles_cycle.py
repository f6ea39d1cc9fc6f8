"""Ensembles of a case with [[steps]]: each run's capillary cycle is tetrapore.cycle on
its packing, the records resume, and the aggregate is each branch's mean."""

import json
import shutil

import numpy as np
import pytest

import tetrapore as tp
from tetrapore.case import Case, CaseError
from tetrapore.cli import main
from tetrapore.ensembles.runner import case_key, ensemble, run_dir

SMALL = {
    "name": "small",
    "runs": 3,
    "seed": 11,
    "packing": {"psd": [[1.0, 0.8e-3, 1.2e-3]], "porosity": 0.48, "n": 120},
    "drainage": {"sides": "open", "mode": "continuous"},
    "output": {"p_star_grid": [0.0, 40.0, 81]},
}
#: Primary drainage to its last invasion, main imbibition, secondary drainage to P* 40.
CYCLE = {
    **SMALL,
    "steps": [{"kind": "imbibition", "p_star_end": 0.0}, {"kind": "drainage", "p_star_end": 40.0}],
}


@pytest.fixture(scope="module")
def cycled(tmp_path_factory):
    return ensemble(CYCLE, workers=2, out=tmp_path_factory.mktemp("cycle"), progress=False)


def _same_branches(a, b):
    assert len(a.runs) == len(b.runs)
    for x, y in zip(a.runs, b.runs, strict=True):
        assert [u.direction for u in x.branches] == [v.direction for v in y.branches]
        for u, v in zip(x.branches, y.branches, strict=True):
            for col in ("pc", "p_star", "sw"):
                np.testing.assert_array_equal(getattr(u, col), getattr(v, col))
        assert x.summary["residual_nw"] == y.summary["residual_nw"]


def test_each_run_is_tetrapore_cycle_on_its_packing(cycled):
    case = Case.from_dict(CYCLE)
    sigma, dbar = 0.0728, case.packing.distribution().mean_diameter
    for rec in cycled.runs:
        # Independently: the run's packing, its network, the drainage to its
        # last invasion, then tetrapore.cycle through the case's reversals.
        packing = tp.read_packing(run_dir(cycled.out, rec.index) / "packing.txt")
        network = tp.PoreNetwork.from_packing(packing)
        end = tp.drainage(network, sigma, 0.0, sides="open").pc[-1]
        alone = tp.cycle(network, [end, 0.0, 40.0 * sigma / dbar], sigma, 0.0, sides="open")
        assert len(rec.branches) == len(alone.branches) == 3
        for mine, ref in zip(rec.branches, alone.branches, strict=True):
            assert mine.direction == ref.direction
            np.testing.assert_array_equal(mine.pc, ref.pc)
            np.testing.assert_array_equal(mine.sw, ref.sw)
            np.testing.assert_array_equal(mine.p_star, ref.pc * (dbar / sigma))
        assert rec.summary["residual_nw"] == alone.residual_nw
        assert rec.summary["reversals_pa"] == list(alone.reversals)
        # The drainage curve is recorded as without steps.
        np.testing.assert_array_equal(rec.pc, tp.drainage(network, sigma, 0.0, sides="open").pc)


def test_branches_obey_the_physics(cycled):
    for rec in cycled.runs:
        nw = rec.summary["residual_nw"]
        assert 0.0 <= nw <= 1.0
        imb = rec.branches[1]
        assert nw == pytest.approx(1.0 - imb.sw[-1], abs=1e-15)
        for b in rec.branches:
            assert np.all((b.sw >= 0) & (b.sw <= 1))
            rising = b.direction == "drainage"
            # Pc rises along a drainage and Sw falls; both the other way on an imbibition.
            assert np.all(np.diff(b.pc) >= 0) if rising else np.all(np.diff(b.pc) <= 0)
            # (to round-off: tetrapore.cycle sums the Sw at the reversal anew, from the state)
            ds = np.diff(b.sw)
            assert np.all(ds <= 1e-15) if rising else np.all(ds >= -1e-15)
        # Each branch starts where the one before reversed.
        for u, v in zip(rec.branches, rec.branches[1:], strict=False):
            assert v.pc[0] == u.pc[-1] and v.sw[0] == pytest.approx(u.sw[-1], abs=1e-15)


def test_branch_means_are_the_runs_step_functions(cycled):
    means = cycled.branch_curves()
    assert [m[0] for m in means] == ["drainage", "imbibition", "drainage"]
    grid = cycled.p_star_grid
    for k, (direction, p_star, mean, std) in enumerate(means):
        curves = [(r.branches[k].sw, r.branches[k].p_star) for r in cycled.runs]
        # Exactly the grid points inside every run's branch.
        lo = max(ps.min() for _, ps in curves)
        hi = min(ps.max() for _, ps in curves)
        np.testing.assert_array_equal(p_star, grid[(grid >= lo) & (grid <= hi)])
        assert p_star.size > 0 and np.all(std >= 0)
        for g, m in zip(p_star, mean, strict=True):
            # By hand: Sw after every event at P* <= g (drainage) or >= g (imbibition).
            at = [
                sw[ps <= g].min() if direction == "drainage" else sw[ps >= g].max()
                for sw, ps in curves
            ]
            assert m == pytest.approx(np.mean(at), abs=1e-12)
    head = cycled.headline()
    nw = [r.summary["residual_nw"] for r in cycled.runs]
    assert head["residual_nw_mean"] == pytest.approx(np.mean(nw), rel=1e-12)
    assert head["residual_nw_std"] == pytest.approx(np.std(nw), rel=1e-12)
    assert "residual non-wetting saturation" in cycled.summary()
    saved = json.loads((cycled.out / "summary.json").read_text())
    assert saved["residual_nw_mean"] == head["residual_nw_mean"]
    rows = (cycled.out / "branch_curves.csv").read_text().splitlines()
    assert rows[0] == "branch,direction,p_star,sw_mean,sw_std"
    assert len(rows) - 1 == sum(m[1].size for m in means)


def test_resume_reuses_finished_runs_with_steps(tmp_path, cycled):
    part = ensemble(CYCLE, runs=2, workers=1, out=tmp_path, progress=False)
    assert part.reused == 0
    stamp = (run_dir(tmp_path, 0) / "summary.json").stat().st_mtime_ns
    full = ensemble(CYCLE, workers=1, out=tmp_path, progress=False)
    assert full.reused == 2
    assert (run_dir(tmp_path, 0) / "summary.json").stat().st_mtime_ns == stamp
    _same_branches(full, cycled)


def test_damaged_branches_are_recomputed(tmp_path, cycled):
    out = tmp_path / "out"
    shutil.copytree(cycled.out, out)
    (run_dir(out, 0) / "branches.csv").unlink()
    path = run_dir(out, 1) / "branches.csv"
    lines = path.read_text().splitlines(keepends=True)
    path.write_text("".join(lines[: len(lines) // 2]))
    resumed = ensemble(CYCLE, workers=1, out=out, progress=False)
    assert resumed.reused == 1 and sorted(resumed.damaged) == [0, 1]
    assert "branches.csv is missing" in resumed.damaged[0]
    assert "branches.csv differs from the checksum" in resumed.damaged[1]
    _same_branches(resumed, cycled)


def test_the_case_key_covers_the_steps(tmp_path):
    other = {**CYCLE, "steps": [{"kind": "imbibition", "p_star_end": 0.0, "snap_off": False}]}
    assert len({case_key(Case.from_dict(c)) for c in (SMALL, CYCLE, other)}) == 3
    ensemble(SMALL, runs=1, workers=1, out=tmp_path, progress=False)
    with pytest.raises(ValueError, match="holds the runs of another case"):
        ensemble(CYCLE, runs=1, workers=1, out=tmp_path, progress=False)


def test_without_steps_the_records_are_as_before(tmp_path):
    res = ensemble(SMALL, runs=1, workers=1, out=tmp_path, progress=False)
    folder = run_dir(tmp_path, 0)
    assert {p.name for p in folder.iterdir()} == {"packing.txt", "curve.csv", "summary.json"}
    summary = json.loads((folder / "summary.json").read_text())
    assert set(summary["files"]) == {"packing.txt", "curve.csv"}
    assert not {"residual_nw", "reversals_pa", "reversals_p_star"} & set(summary)
    assert set(summary["timings"]) == {"packing_s", "network_and_drainage_s"}
    assert res.runs[0].branches == () and res.branch_curves() == []
    assert "residual_nw_mean" not in res.headline()
    assert not (tmp_path / "branch_curves.csv").exists()
    with pytest.raises(ValueError, match="has no \\[\\[steps\\]\\]"):
        res.plot_hysteresis()


def test_an_imbibition_above_the_drainage_end_is_a_case_error(tmp_path):
    # The drainage ends at its last invasion, far below P* 1000: known only once it ran.
    bad = {**SMALL, "steps": [{"kind": "imbibition", "p_star_end": 1000.0}]}
    Case.from_dict(bad)  # parses: the end of the drainage is not known yet
    with pytest.raises(CaseError, match=r"steps\[0\]\.p_star_end: .* must be below the end of"):
        ensemble(bad, runs=1, workers=1, out=tmp_path, progress=False)


def test_dask_gives_the_same_cycles(tmp_path, cycled):
    distributed = pytest.importorskip("dask.distributed")
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        on_dask = ensemble(CYCLE, scheduler=client, out=tmp_path, progress=False)
    _same_branches(on_dask, cycled)


def test_run_command_and_hysteresis_figure(tmp_path, capsys, cycled):
    import matplotlib

    matplotlib.use("Agg")
    case = tmp_path / "cycle.toml"
    case.write_text(
        'name = "small"\nruns = 2\nseed = 11\n'
        "[packing]\npsd = [[1.0, 0.8e-3, 1.2e-3]]\nporosity = 0.48\nn = 120\n"
        '[drainage]\nsides = "open"\nmode = "continuous"\n'
        "[output]\np_star_grid = [0.0, 40.0, 81]\n"
        '[[steps]]\nkind = "imbibition"\np_star_end = 0.0\n'
        '[[steps]]\nkind = "drainage"\np_star_end = 40.0\n'
    )
    assert Case.from_toml(case) == Case.from_dict({**CYCLE, "runs": 2})
    out = tmp_path / "out"
    assert main(["run", str(case), "-o", str(out), "--workers", "1", "--quiet"]) == 0
    printed = capsys.readouterr().out
    assert "residual non-wetting saturation" in printed
    for stem in ("hysteresis_pstar_sw", "figure5_pstar_sw"):
        assert (out / f"{stem}.png").stat().st_size > 0 and (out / f"{stem}.pdf").exists()
    for i in range(2):
        rows = (run_dir(out, i) / "branches.csv").read_text().splitlines()
        assert rows[0] == "branch,direction,pc_pa,p_star,sw"
        last = cycled.runs[i].branches[-1]
        k, direction, *values = rows[-1].split(",")
        assert (int(k), direction) == (2, "drainage")
        assert [float(v) for v in values] == [last.pc[-1], last.p_star[-1], last.sw[-1]]
