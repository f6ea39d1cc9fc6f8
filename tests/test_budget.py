"""Budgets: what a job needs is estimated from the machine's own numbers, and
the limit between accepted and refused is where the estimate says."""

import math
from pathlib import Path

import pytest

from tetrapore import budget
from tetrapore.case import Case
from tetrapore.packing.grain_size import GrainSizeDistribution


def test_total_memory_is_the_operating_systems():
    meminfo = Path("/proc/meminfo")
    if not meminfo.exists():
        pytest.skip("no /proc/meminfo")
    kb = next(
        int(line.split()[1])
        for line in meminfo.read_text().splitlines()
        if line.startswith("MemTotal:")
    )
    # MemTotal leaves out the memory the kernel reserves at boot: a few percent.
    assert 0.9 < kb * 1024 / budget.total_memory() <= 1.0


def test_spheres_in_a_box_of_equal_spheres():
    d = 1e-3
    psd = GrainSizeDistribution.monodisperse(d)
    box = [0, 0, 0, 0.02, 0.03, 0.05]
    expected = 0.02 * 0.03 * 0.05 * (1 - 0.4) / (math.pi / 6 * d**3)
    assert budget.spheres_in_box(psd, 0.4, box) == round(expected)
    assert budget.spheres_in_box(psd, 0.4, 0.02) == round(0.02**3 * 0.6 / (math.pi / 6 * d**3))


@pytest.mark.parametrize("workers", [1, 2, 7])
def test_the_largest_accepted_packing_is_max_spheres(workers):
    most = budget.max_spheres(workers)
    assert most > 10_000  # any machine that builds the package fits a small packing
    budget.check_spheres(most, workers=workers)
    with pytest.raises(budget.BudgetError, match=rf"use at most {most:,} spheres"):
        budget.check_spheres(most + 1, workers=workers)


def test_ensemble_estimates_and_disk_limit(tmp_path, monkeypatch):
    case = Case.from_dict({"runs": 10, "packing": {"n": 500}})
    plan = budget.check_ensemble(case, 10, 2, tmp_path)
    assert plan["spheres"] == 500
    per_run = budget.SECONDS_PER_RUN + 500 * budget.SECONDS_PER_SPHERE
    assert plan["seconds"] == pytest.approx(10 * per_run / 2)
    need = plan["disk_bytes"]
    monkeypatch.setattr(budget, "free_disk", lambda folder: need)
    budget.check_ensemble(case, 10, 2, tmp_path)  # exactly enough
    monkeypatch.setattr(budget, "free_disk", lambda folder: need - 1)
    with pytest.raises(budget.BudgetError, match=r"of disk in .*use at most 9 runs"):
        budget.check_ensemble(case, 10, 2, tmp_path)


def test_free_disk_of_a_folder_not_made_yet(tmp_path):
    assert budget.free_disk(tmp_path / "a" / "b") == budget.free_disk(tmp_path) > 0


def test_ensemble_estimate_counts_the_branches_of_a_cycle(tmp_path):
    plain = {"runs": 10, "packing": {"n": 500}}
    steps = [{"kind": "imbibition", "p_star_end": 0.0}, {"kind": "drainage", "p_star_end": 9.0}]
    a = budget.check_ensemble(Case.from_dict(plain), 10, 2, tmp_path)
    b = budget.check_ensemble(Case.from_dict({**plain, "steps": steps}), 10, 2, tmp_path)
    # Three branches a run: their points and their rows of branches.csv.
    points = 10 * 500 * 3 * budget.BRANCH_POINTS_PER_SPHERE * 3 * 8
    assert b["memory_bytes"] - a["memory_bytes"] == pytest.approx(points)
    rows = 10 * 500 * 3 * budget.BRANCH_DISK_PER_SPHERE + 30 * 301 * 3
    assert b["disk_bytes"] - a["disk_bytes"] == pytest.approx(rows)
