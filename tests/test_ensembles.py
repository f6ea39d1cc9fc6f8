"""Ensembles: the same numbers run by run, on processes or on a Dask cluster,
and resumable after a kill."""

import json
import os
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from tetrapore._model import MODEL_REVISION
from tetrapore.case import Case
from tetrapore.ensembles.runner import ensemble, run_dir, run_one

SMALL = {
    "name": "small",
    "runs": 4,
    "seed": 11,
    "packing": {"psd": [[1.0, 0.8e-3, 1.2e-3]], "porosity": 0.48, "n": 120},
    "drainage": {"sides": "open", "mode": "continuous"},
    "output": {"p_star_grid": [0.0, 40.0, 81]},
}


def _same(a, b):
    assert len(a.runs) == len(b.runs)
    for x, y in zip(a.runs, b.runs, strict=True):
        np.testing.assert_array_equal(x.pc, y.pc)
        np.testing.assert_array_equal(x.sw, y.sw)
        assert x.summary["residual_sw"] == y.summary["residual_sw"]
    for u, v in zip(a.mean_curve(), b.mean_curve(), strict=True):
        np.testing.assert_array_equal(u, v)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    return ensemble(SMALL, workers=2, out=tmp_path_factory.mktemp("ref"), progress=False)


def test_ensemble_equals_runs_one_by_one(reference):
    case = Case.from_dict(SMALL)
    for i, rec in enumerate(reference.runs):
        alone = run_one(case.to_dict(), i)
        np.testing.assert_array_equal(alone["curve"][:, 0], rec.pc)
        np.testing.assert_array_equal(alone["curve"][:, 2], rec.sw)
        assert alone["summary"]["seed"] == SMALL["seed"] + i
    # Different seeds give different packings and curves.
    assert not np.array_equal(reference.runs[0].sw, reference.runs[1].sw)
    # The aggregate: mean of the runs' step functions; Sw in [0, 1], non-increasing.
    grid, mean, std = reference.mean_curve()
    assert np.all(np.diff(mean) <= 1e-15) and mean[0] == 1.0 and np.all(std >= 0)
    for g in grid[::10]:  # by hand: each run's Sw after every event at P* <= g
        at = [
            min([sw for sw, ps in zip(r.sw, r.p_star, strict=True) if ps <= g], default=1.0)
            for r in reference.runs
        ]
        assert mean[list(grid).index(g)] == pytest.approx(np.mean(at), abs=1e-12)
    pts = reference.points
    assert len(pts) == sum(len(r.sw) for r in reference.runs)
    head = json.loads((reference.out / "summary.json").read_text())
    res = [r.summary["residual_sw"] for r in reference.runs]
    assert head["residual_sw_mean"] == pytest.approx(np.mean(res), rel=1e-12)


def test_rerun_reuses_finished_runs(tmp_path, reference):
    part = ensemble(SMALL, runs=2, workers=1, out=tmp_path, progress=False)
    assert part.reused == 0
    stamp = (run_dir(tmp_path, 0) / "summary.json").stat().st_mtime_ns
    full = ensemble(SMALL, workers=2, out=tmp_path, progress=False)
    assert full.reused == 2
    assert (run_dir(tmp_path, 0) / "summary.json").stat().st_mtime_ns == stamp
    _same(full, reference)


def test_other_case_in_the_same_folder_is_refused(tmp_path):
    ensemble(SMALL, runs=1, workers=1, out=tmp_path, progress=False)
    before = {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()}
    other = {**SMALL, "seed": 12}
    with pytest.raises(ValueError, match="another case"):
        ensemble(other, runs=1, workers=1, out=tmp_path, progress=False)
    # Nothing in the folder changed, case.json included.
    assert {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()} == before
    # Without case.json (a folder of runs only), the runs' own keys refuse it, and
    # still nothing is written.
    (tmp_path / "case.json").unlink()
    del before[tmp_path / "case.json"]
    with pytest.raises(ValueError, match="holds a run of another case"):
        ensemble(other, runs=1, workers=1, out=tmp_path, progress=False)
    assert {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()} == before


def test_runs_of_another_model_revision_are_refused(tmp_path):
    # A run written by code whose numbers differ (an older revision, or one from
    # before runs recorded it) is not mixed with new ones, and nothing is written.
    ensemble(SMALL, runs=1, workers=1, out=tmp_path, progress=False)
    path = run_dir(tmp_path, 0) / "summary.json"
    summary = json.loads(path.read_text())
    assert summary["model_revision"] == MODEL_REVISION
    # Runs from before the field are revision 1.
    for old, revision in (({**summary, "model_revision": MODEL_REVISION - 1}, MODEL_REVISION - 1),
                          ({k: v for k, v in summary.items() if k != "model_revision"}, 1)):
        path.write_text(json.dumps(old))
        before = {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()}
        with pytest.raises(ValueError, match=f"revision {revision} of tetrapore's model"):
            ensemble(SMALL, runs=1, workers=1, out=tmp_path, progress=False)
        assert {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()} == before


def test_damaged_runs_are_recomputed_and_only_they(tmp_path, reference):
    out = tmp_path / "out"
    shutil.copytree(reference.out, out)
    stamp = (run_dir(out, 0) / "summary.json").stat().st_mtime_ns
    summary1 = run_dir(out, 1) / "summary.json"
    summary1.write_text(summary1.read_text()[:100])  # cut mid-way: not JSON
    (run_dir(out, 2) / "curve.csv").unlink()
    curve3 = run_dir(out, 3) / "curve.csv"
    lines = curve3.read_text().splitlines(keepends=True)
    curve3.write_text("".join(lines[: len(lines) // 2]))  # cut at a line boundary
    resumed = ensemble(SMALL, workers=1, out=out, progress=False)
    assert resumed.reused == 1 and sorted(resumed.damaged) == [1, 2, 3]
    assert "summary.json is not valid JSON" in resumed.damaged[1]
    assert "curve.csv is missing" in resumed.damaged[2]
    assert "differs from the checksum" in resumed.damaged[3]
    assert "3 damaged runs recomputed: run 1, run 2, run 3" in resumed.summary()
    assert (run_dir(out, 0) / "summary.json").stat().st_mtime_ns == stamp
    _same(resumed, reference)
    head = json.loads((out / "summary.json").read_text())
    assert sorted(head["recomputed_damaged_runs"]) == ["1", "2", "3"]
    # The recomputed files hold what their summaries say: the next resume reuses all.
    assert ensemble(SMALL, workers=1, out=out, progress=False).reused == 4


def test_a_checksum_cannot_hide_a_row_count_mismatch(tmp_path, reference):
    # A summary edited to match a cut curve's checksum still disagrees on the rows.
    out = tmp_path / "out"
    shutil.copytree(reference.out, out)
    from tetrapore._files import sha256

    folder = run_dir(out, 0)
    lines = (folder / "curve.csv").read_text().splitlines(keepends=True)
    (folder / "curve.csv").write_text("".join(lines[:-1]))
    s = json.loads((folder / "summary.json").read_text())
    s["files"]["curve.csv"]["sha256"] = sha256(folder / "curve.csv")
    (folder / "summary.json").write_text(json.dumps(s))
    resumed = ensemble(SMALL, runs=1, workers=1, out=out, progress=False)
    assert "rows, the summary says" in resumed.damaged[0]
    _same(resumed, ensemble(SMALL, runs=1, workers=1, out=out, progress=False))


def test_dask_local_cluster_gives_the_same_results(tmp_path, reference):
    distributed = pytest.importorskip("dask.distributed")
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        on_dask = ensemble(SMALL, scheduler=client, out=tmp_path, progress=False)
    _same(on_dask, reference)


def test_killed_run_resumes_without_redoing_finished_runs(tmp_path, reference):
    case_file = tmp_path / "small.toml"
    case_file.write_text(
        'name = "small"\nruns = 4\nseed = 11\n'
        "[packing]\npsd = [[1.0, 0.8e-3, 1.2e-3]]\nporosity = 0.48\nn = 120\n"
        '[drainage]\nsides = "open"\nmode = "continuous"\n'
        "[output]\np_star_grid = [0.0, 40.0, 81]\n"
    )
    out = tmp_path / "out"
    cmd = [
        sys.executable,
        "-m",
        "tetrapore.cli",
        "run",
        str(case_file),
        "-o",
        str(out),
        "--workers",
        "1",
        "--no-figures",
        "--quiet",
    ]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while not (run_dir(out, 0) / "summary.json").exists():
        assert time.time() < deadline and proc.poll() is None
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    assert proc.wait(timeout=60) == 130
    finished = [i for i in range(4) if (run_dir(out, i) / "summary.json").exists()]
    assert 1 <= len(finished) < 4
    stamps = {i: os.stat(run_dir(out, i) / "summary.json").st_mtime_ns for i in finished}
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    for i in finished:
        assert os.stat(run_dir(out, i) / "summary.json").st_mtime_ns == stamps[i]
    head = json.loads((out / "summary.json").read_text())
    assert head["reused_runs"] == len(finished)
    resumed = ensemble(SMALL, out=out, progress=False)  # all four are there now
    assert resumed.reused == 4
    _same(resumed, reference)


def test_report_writes_the_three_figures_and_the_vtu(reference):
    import matplotlib

    matplotlib.use("Agg")
    from tetrapore.ensembles.report import slice_pressures, write_figures

    paths = write_figures(reference)
    names = {p.name for p in paths}
    for stem in ("figure5_pstar_sw", "figure6_phases", "figure7_pressures"):
        assert {stem + ".png", stem + ".pdf"} <= names
    assert any(n.endswith("_pores.vtu") for n in names)
    assert all(p.stat().st_size > 0 for p in paths)
    # The slices of figure 6: distinct, increasing, the last at the end of drainage.
    import tetrapore as tp
    from tetrapore.ensembles.runner import drain_packing, run_dir

    packing = tp.read_packing(run_dir(reference.out, 0) / "packing.txt")
    _, result = drain_packing(reference.case, packing)
    pcs = slice_pressures(result)
    assert len(pcs) == 4 and np.all(np.diff(pcs) > 0) and pcs[-1] == result.pc[-1]


def test_unreachable_packings_are_failed_runs_not_a_crash(tmp_path, monkeypatch):
    # Monodisperse spheres cannot reach box porosity 0.40 in so small a box:
    # every seed fails, and the ensemble says so.
    case = {**SMALL, "packing": {**SMALL["packing"], "porosity": 0.40}}
    with pytest.raises(ValueError, match=r"every run of small failed.*not reachable"):
        ensemble(case, runs=2, workers=1, out=tmp_path / "a", progress=False)
    summary = json.loads((run_dir(tmp_path / "a", 0) / "summary.json").read_text())
    assert "not reachable" in summary["failed"]
    # One failing seed among others: the others are kept and the failure reported.
    import tetrapore.ensembles.runner as ens
    from tetrapore.packing.generate import UnreachablePorosityError

    real = ens.make_packing

    def flaky(case, index):
        if index == 1:
            raise UnreachablePorosityError("porosity not reachable for this seed")
        return real(case, index)

    monkeypatch.setattr(ens, "make_packing", flaky)
    res = ensemble(SMALL, runs=3, workers=1, out=tmp_path / "b", progress=False)
    assert [r.index for r in res.runs] == [0, 2] and [r.index for r in res.failed] == [1]
    head = json.loads((tmp_path / "b" / "summary.json").read_text())
    assert head["runs"] == 2 and "1" in head["failed_runs"]
    assert "1 runs failed" in res.summary()
    again = ensemble(SMALL, runs=3, workers=1, out=tmp_path / "b", progress=False)
    assert again.reused == 3  # a failure is a property of the seed: not retried


def test_permeability_of_every_run(tmp_path):
    # Each run's k is the permeability of its own network (rebuilt here from the
    # run's saved packing), and the headline aggregates the runs.
    import tetrapore as tp
    from tetrapore.flow import kozeny_carman

    case = {**SMALL, "runs": 2, "flow": {"permeability": True, "axis": "x", "mu": 2e-3}}
    res = ensemble(case, workers=1, out=tmp_path, progress=False)
    ks = []
    for r in res.runs:
        packing = tp.read_packing(run_dir(tmp_path, r.index) / "packing.txt")
        k = tp.permeability(tp.PoreNetwork.from_packing(packing), axis="x", mu=2e-3)
        assert r.summary["permeability_m2"] == pytest.approx(k.k, rel=1e-9)
        assert r.summary["permeability_darcy"] == pytest.approx(k.k / tp.flow.DARCY, rel=1e-9)
        ratio = r.summary["kozeny_carman_ratio"]
        assert ratio == pytest.approx(r.summary["permeability_m2"] / kozeny_carman(packing))
        assert 0.1 < ratio < 10  # a porous medium of these grains, not a unit slip
        ks.append(r.summary["permeability_m2"])
    head = res.headline()
    assert head["permeability_m2_mean"] == pytest.approx(np.mean(ks), rel=1e-12)
    assert head["permeability_m2_std"] == pytest.approx(np.std(ks), rel=1e-9, abs=1e-30)
    assert "permeability k (x)" in res.summary()
    # Without [flow] nothing changes: no key, no permeability.
    assert "flow" not in Case.from_dict(SMALL).to_dict()
    assert "permeability_m2" not in run_one(Case.from_dict(SMALL).to_dict(), 0)["summary"]


def test_relative_permeabilities_of_every_run(tmp_path):
    # Each run's kr points are those of tetrapore.relative_permeability on its
    # own network and cycle; the ensemble's curves are their means on the Sw grid.
    import tetrapore as tp
    from tetrapore.ensembles.report import write_figures

    steps = [{"kind": "imbibition", "p_star_end": 0.0}]
    case = {**SMALL, "runs": 2, "steps": steps, "drainage": {"p_star_end": 30.0},
            "flow": {"relperm_points": 4}}  # fmt: skip
    res = ensemble(case, workers=1, out=tmp_path, progress=False)
    for r in res.runs:
        packing = tp.read_packing(run_dir(tmp_path, r.index) / "packing.txt")
        net = tp.PoreNetwork.from_packing(packing)
        loops = tp.cycle(net, r.summary["reversals_pa"])
        kr = tp.relative_permeability(net, loops, axis="z", max_points=4)
        np.testing.assert_allclose(r.relperm[:, 2], kr.sw, rtol=1e-12)
        np.testing.assert_allclose(r.relperm[:, 3:], np.column_stack([kr.kr_w, kr.kr_nw]),
                                   rtol=1e-6, atol=1e-12)  # fmt: skip
        assert np.all(r.relperm[:, 3] + r.relperm[:, 4] <= 1 + 1e-9)
    curves = res.relperm_curves(np.linspace(0, 1, 11))
    assert [c[0] for c in curves] == ["drainage", "imbibition"]
    _, sw, mw, sdw, _, _ = curves[0]
    by_hand = []
    for r in res.runs:
        pts = r.relperm[r.relperm[:, 0] == 0]
        order = np.argsort(pts[:, 2], kind="stable")  # points of equal Sw keep their order
        by_hand.append(np.interp(sw, pts[order, 2], pts[order, 3]))
    np.testing.assert_allclose(mw, np.mean(by_hand, axis=0), rtol=1e-12)
    np.testing.assert_allclose(sdw, np.std(by_hand, axis=0), rtol=1e-9, atol=1e-15)
    assert (tmp_path / "relperm_curves.csv").is_file()
    assert any(p.name == "relperm_sw.png" for p in write_figures(res, vtk=False))
    # A resume reads the points back; a damaged kr file is recomputed.
    again = ensemble(case, workers=1, out=tmp_path, progress=False)
    assert again.reused == 2
    np.testing.assert_array_equal(again.runs[0].relperm, res.runs[0].relperm)
    with open(run_dir(tmp_path, 1) / "relperm.csv", "a") as f:
        f.write("0,1,1,1,1\n")
    third = ensemble(case, workers=1, out=tmp_path, progress=False)
    assert third.reused == 1 and 1 in third.damaged


def test_chi_of_every_run(tmp_path):
    # Each run's chi points are tetrapore.capillary_path on its own network at the
    # pressures it picked; chi = 1 at Sw = 1 and in [0, 1] along the drainage.
    import tetrapore as tp
    from tetrapore.ensembles.report import write_figures

    case = {**SMALL, "runs": 2, "mechanics": {"chi_points": 5}}
    res = ensemble(case, workers=1, out=tmp_path, progress=False)
    for r in res.runs:
        packing = tp.read_packing(run_dir(tmp_path, r.index) / "packing.txt")
        net = tp.PoreNetwork.from_packing(packing)
        path = tp.capillary_path(net, tp.drainage(net), r.chi[:, 0])
        np.testing.assert_allclose(r.chi[:, 2], path.chi, rtol=1e-9)
        np.testing.assert_allclose(r.chi[:, 3], path.a_nw["total"], rtol=1e-9)
        ok = np.isfinite(r.chi[:, 2])
        assert np.all((r.chi[ok, 2] >= -1e-9) & (r.chi[ok, 2] <= 1 + 1e-9))
        assert r.chi[0, 1] == 1.0 and r.chi[0, 3] == 0.0  # the start: Sw = 1, no interface
    sw, mc, sdc, ma, sda = res.chi_curve(np.linspace(0, 1, 21))
    assert len(sw) and np.all(sdc >= 0) and np.all(sda >= 0) and np.all(ma >= 0)
    assert np.all((mc >= -1e-9) & (mc <= 1 + 1e-9))
    assert (tmp_path / "chi_curve.csv").is_file()
    assert any(p.name == "chi_sw.png" for p in write_figures(res, vtk=False))
    assert ensemble(case, workers=1, out=tmp_path, progress=False).reused == 2
