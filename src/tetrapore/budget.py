"""Will it fit? Memory, disk and time of a job, estimated before it starts.

The costs per sphere were measured on this project's reference machine (see
docs/model.md, "Command line and ensembles"); the memory and disk that a job
may use are read from the operating system. A job that cannot fit is refused
at once with `BudgetError`, naming the limit and the largest job that would
fit, instead of running for hours and dying with `MemoryError`.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

#: Peak memory of one run (DEM packing, network, drainage), bytes a sphere, with margin.
BYTES_PER_SPHERE = 4_000
#: Memory of a worker process before its first sphere (interpreter, numpy, the core), bytes.
BYTES_PER_PROCESS = 150_000_000
#: Disk of one finished run: packing.txt, curve.csv, bytes a sphere, plus the summary.
DISK_PER_SPHERE = 200
DISK_PER_RUN = 4_000
#: Recorded curve points a sphere (continuous mode records one a Haines jump).
POINTS_PER_SPHERE = 0.5
#: A cycle's branches (a case with steps), each: points and bytes of branches.csv
#: a sphere (the paper's case: 0.49 points a sphere on primary drainage, 0.78 on
#: main imbibition, 69 bytes a row).
BRANCH_POINTS_PER_SPHERE = 1.0
BRANCH_DISK_PER_SPHERE = 70
#: Wall time of one run on one core, seconds: fixed part and part a sphere (the
#: packing dominates). The fast generator: 0.3-0.5 s for the paper's 912
#: spheres, 1.5 ms a sphere at 1e4, 1.8 ms at 1e5 (benchmarks/results/packing.md);
#: REFD is about ten times slower near the paper's case.
SECONDS_PER_RUN = 0.3
SECONDS_PER_SPHERE = 1.5e-3
#: One point of relative permeability (two solves), seconds a sphere (1.6 s for 10
#: points of a 912-sphere network of the paper's case, SuperLU and multigrid).
RELPERM_SECONDS_PER_SPHERE_POINT = 1.8e-4
#: One point of capillary forces and chi, seconds a sphere (55 ms on the paper's case).
CHI_SECONDS_PER_SPHERE_POINT = 6e-5
#: Share of the machine's memory a job may plan to use.
MEMORY_SHARE = 0.8


class BudgetError(ValueError):
    """A job that cannot fit on this machine; the message says what would."""


def total_memory() -> int:
    """Physical memory of this machine in bytes (from the operating system)."""
    return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")


def _gb(nbytes: float) -> str:
    for unit, size in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6)):
        if nbytes >= size:
            return f"{nbytes / size:.3g} {unit}"
    return f"{nbytes:.0f} bytes"


def _duration(seconds: float) -> str:
    for unit, size in (("years", 3.15e7), ("days", 86400.0), ("h", 3600.0), ("min", 60.0)):
        if seconds >= size:
            return f"{seconds / size:.3g} {unit}"
    return f"{seconds:.0f} s"


def spheres_in_box(psd, porosity: float, box) -> int:
    """Number of grains of a distribution that a box holds at a porosity (box in m)."""
    from tetrapore.packing.generate import _as_box, _as_psd

    b = _as_box(box)
    volume = float((b[1] - b[0]).prod())
    return round(volume * (1.0 - porosity) / _as_psd(psd).mean_grain_volume)


def max_spheres(workers: int = 1) -> int:
    """The largest packing whose runs fit in memory, `workers` at a time."""
    room = MEMORY_SHARE * total_memory() / max(1, workers) - BYTES_PER_PROCESS
    return max(0, int(room // BYTES_PER_SPHERE))


def check_spheres(n: int, *, workers: int = 1, what: str = "a packing") -> None:
    """Refuse runs of `n` spheres that do not fit in memory `workers` at a time."""
    need = workers * (BYTES_PER_PROCESS + n * BYTES_PER_SPHERE)
    have = MEMORY_SHARE * total_memory()
    if need > have:
        most = max_spheres(workers)
        per = f" on {workers} workers at once" if workers > 1 else ""
        raise BudgetError(
            f"{what} of {n:,} spheres needs about {_gb(need)} of memory{per}; this machine "
            f"has {_gb(total_memory())}: use at most {most:,} spheres"
            + (" or fewer workers" if workers > 1 else "")
        )


def check_packing(psd, porosity: float, *, n=None, box=None, workers: int = 1) -> int:
    """Refuse a DEM packing (given n or a box in m) that does not fit; returns its n."""
    if n is None:
        n = spheres_in_box(psd, porosity, box)
        most = max_spheres(workers)
        if n > most:
            raise BudgetError(
                f"this box holds about {n:,} spheres at porosity {porosity:g}, which need "
                f"about {_gb(workers * (BYTES_PER_PROCESS + n * BYTES_PER_SPHERE))} of memory; "
                f"this machine has {_gb(total_memory())}: shrink each side of the box by a "
                f"factor {(n / max(most, 1)) ** (1 / 3):.3g} (at most {most:,} spheres)"
            )
    check_spheres(n, workers=workers)
    return n


def count_lines(path) -> int:
    """Lines of a text file (an upper bound on its spheres), by counting newlines."""
    count = 0
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 22), b""):
            count += block.count(b"\n")
    return count + 1


def free_disk(folder) -> int:
    """Free bytes on the file system that holds `folder` (or its nearest existing parent)."""
    folder = Path(folder).absolute()
    while not folder.exists():
        folder = folder.parent
    return shutil.disk_usage(folder).free


def check_ensemble(case, runs: int, workers: int, out) -> dict:
    """Refuse an ensemble that cannot fit in memory or on disk; returns the estimates.

    Memory: `workers` runs at once, plus the curves of all runs and the mean
    curve on the case's P* grid held by the calling process. Disk: every
    run's files. Returns ``{"spheres", "memory_bytes", "disk_bytes", "seconds",
    "duration"}`` (the time on one core a run, shared by the workers; "duration"
    is it in words).
    """
    p = case.packing
    if p.file is not None:
        if not Path(p.file).is_file():
            raise ValueError(f"packing.file {p.file} is not a file")
        n = count_lines(p.file)
        check_spheres(n, workers=workers, what=f"packing.file ({p.file})")
    else:
        n = check_packing(p.distribution(), p.porosity, n=p.n, box=p.box, workers=workers)
    grid = int(case.p_star_grid[2])
    branches = len(case.steps) + 1 if case.steps else 0
    points = POINTS_PER_SPHERE + branches * BRANCH_POINTS_PER_SPHERE
    per_run = n * points * 3 * 8 + 2_000  # a run's curves and summary
    held = runs * per_run + 8 * grid * (runs + 4)  # the curves, then the mean over the grid
    have = MEMORY_SHARE * total_memory() - workers * (BYTES_PER_PROCESS + n * BYTES_PER_SPHERE)
    if held > have:
        fit_runs = int(max(0, have - 32 * grid) // (per_run + 8 * grid))
        fit_grid = int(max(0, have - runs * per_run) // (8 * (runs + 4)))
        fixes = [f"at most {fit_runs:,} runs"] if fit_runs >= 1 else []
        fixes += [f"at most {fit_grid:,} P* grid points"] if fit_grid >= 2 else []
        raise BudgetError(
            f"{runs:,} run(s) of {n:,} spheres with a P* grid of {grid:,} points need about "
            f"{_gb(held)} of memory for their curves; this machine has {_gb(total_memory())}: "
            f"use {' or '.join(fixes) or 'fewer runs and grid points'}"
        )
    run_disk = n * (DISK_PER_SPHERE + branches * BRANCH_DISK_PER_SPHERE) + DISK_PER_RUN
    disk = runs * run_disk + 30 * grid * (1 + branches)
    free = free_disk(out)
    if disk > free:
        fit = int(max(0, free - 30 * grid * (1 + branches)) // run_disk)
        fewer = f"at most {fit:,} runs or " if fit >= 1 else ""
        raise BudgetError(
            f"{runs:,} run(s) of {n:,} spheres need about {_gb(disk)} of disk in {out}; "
            f"{_gb(free)} are free: use {fewer}a folder on a larger disk"
        )
    kr_points = case.flow.relperm_points * max(1, branches)
    per_sphere = (
        SECONDS_PER_SPHERE
        + kr_points * RELPERM_SECONDS_PER_SPHERE_POINT
        + case.mechanics.chi_points * CHI_SECONDS_PER_SPHERE_POINT
    )
    seconds = runs * (SECONDS_PER_RUN + n * per_sphere) / max(1, workers)
    return {
        "spheres": n,
        "memory_bytes": held,
        "disk_bytes": disk,
        "seconds": seconds,
        "duration": _duration(seconds),
    }
