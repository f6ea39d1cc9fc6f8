"""Ensembles: many random packings of one case, each packed, networked and drained
(and, when the case has [[steps]], taken through its capillary cycle).

Each run i of a case uses seed ``case.seed + i`` and depends on nothing else,
so an ensemble gives the same numbers on one process, many, or a Dask
cluster. Every finished run is saved at once under ``out/runs/run_NNNN/``
(packing, curve, the cycle's branches with steps, summary; the summary is
written last and marks the run as done), and a rerun of the same case skips
finished runs: a kill or Ctrl-C loses only the runs under way.

Workers compute and return their results; only the calling process writes
files, so a Dask cluster needs no shared file system.
"""

from __future__ import annotations

import csv
import hashlib
import json
import os
import signal
import sys
import time
from dataclasses import dataclass, field
from multiprocessing import get_context
from pathlib import Path

import numpy as np

from tetrapore._files import atomic_path, sha256
from tetrapore._model import MODEL_REVISION
from tetrapore.budget import check_ensemble
from tetrapore.case import RUNS_WITH_FILE, Case, CaseError
from tetrapore.displacement.curves import write_curve_csv


def case_key(case: Case) -> str:
    """Hash of everything that makes a run's numbers (not the number of runs)."""
    d = case.to_dict()
    d.pop("runs", None)
    d.pop("output", None)
    return hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()[:16]


def make_packing(case: Case, index: int):
    """The packing of run `index` (seed ``case.seed + index``) and the Dbar (m) of its P*.

    Dbar is the distribution's mass-weighted mean diameter, the same for every
    run; for a packing read from a file, that of its spheres.
    """
    import tetrapore as tp
    from tetrapore.packing.generate import generate_packing

    p = case.packing
    if p.file is not None:
        packing = tp.read_packing(p.file)
        d = 2.0 * packing.radii
        return packing, float(np.sum(d**4) / np.sum(d**3))
    psd = p.distribution()
    options = {} if p.start_friction is None else {"start_friction": p.start_friction}
    packing = generate_packing(
        psd,
        p.porosity,
        n=p.n,
        box=p.box,
        seed=case.seed + index,
        friction=p.friction,
        threads=1,
        progress=False,
        periodic=p.periodic or False,
        **options,
    )
    return packing, psd.mean_diameter


def drain_packing(case: Case, packing, *, threads: int = 1):
    """The network of a packing and its drainage as the case says: (network, result)."""
    import tetrapore as tp

    d = case.drainage
    network = tp.PoreNetwork.from_packing(packing, theta=d.theta_deg, degrees=True, threads=threads)
    if d.mode == "continuous":
        mode = {"continuous": True}
    elif d.steps is not None:
        mode = {"steps": d.steps}
    else:
        mode = {"pressures": np.asarray(d.pressures)}
    result = tp.drainage(
        network,
        sigma=d.sigma,
        theta=np.radians(d.theta_deg),
        sides=d.sides,
        window=case.window(packing.box),
        **mode,
    )
    return network, result


def cycle_packing(case: Case, network, result, dbar: float):
    """The capillary cycle of the case's [[steps]] on a network: a `CycleResult`.

    `result` is the network's drainage as the case says (`drain_packing`):
    where it ends is the end of the primary drainage unless the case gives
    one; `dbar` (m) converts the steps' P* to Pa.
    """
    import tetrapore as tp

    d = case.drainage
    return tp.cycle(
        network,
        case.reversals(dbar, float(result.pc[-1])),
        d.sigma,
        np.radians(d.theta_deg),
        sides=d.sides,
        window=case.window(network.packing.box),
        **case.imbibition_options(),
    )


def permeability_summary(case: Case, network) -> dict:
    """The single-phase permeability of a run's network along the case's flow axis:
    k in m^2 and darcy, and its ratio to Kozeny-Carman of the packing."""
    from tetrapore.flow import kozeny_carman, permeability

    k = permeability(network, axis=case.flow.axis, mu=case.flow.mu, threads=1)
    return {
        "permeability_m2": k.k,
        "permeability_darcy": k.k_darcy,
        "kozeny_carman_ratio": k.k / kozeny_carman(network.packing),
    }


def run_one(case_dict: dict, index: int) -> dict:
    """Pack, network, drain (and cycle, with steps) run `index` of a case;
    returns plain data (picklable).

    Runs single-threaded: ensembles get their parallelism from running many
    runs at once.
    """
    from tetrapore.packing.generate import UnreachablePorosityError

    case = Case.from_dict(case_dict)
    t0 = time.perf_counter()
    try:
        packing, dbar = make_packing(case, index)
    except UnreachablePorosityError as exc:
        # A property of this seed's packing, not a fault: the run is recorded
        # as failed (with why) and the others go on.
        summary = {
            "index": index,
            "seed": case.seed + index,
            "case_key": case_key(case),
            "model_revision": MODEL_REVISION,
            "failed": str(exc),
        }
        return {"summary": summary, "curve": None, "packing": None}
    t1 = time.perf_counter()
    network, result = drain_packing(case, packing)
    t2 = time.perf_counter()
    to_star = dbar / case.drainage.sigma
    summary = {
        "index": index,
        "seed": case.seed + index,
        "case_key": case_key(case),
        "model_revision": MODEL_REVISION,
        "n_spheres": packing.n,
        "porosity_box": packing.porosity,
        "n_pores": network.n_pores,
        "n_throats": network.n_throats,
        "mean_diameter_m": dbar,
        "breakthrough_pa": _finite(result.breakthrough_pc),
        "breakthrough_p_star": _finite(result.breakthrough_pc * to_star),
        "residual_sw": float(result.residual_sw),
        "n_trapped_clusters": len(result.trapped),
        "timings": {"packing_s": t1 - t0, "network_and_drainage_s": t2 - t1},
    }
    record = {
        "summary": summary,
        "curve": np.column_stack([result.pc, result.pc * to_star, result.sw]),
        "packing": (
            packing.centres, packing.radii, packing.box, packing.metadata, packing.periodic
        ),
    }
    if case.flow.permeability:
        summary.update(permeability_summary(case, network))
        summary["timings"]["permeability_s"] = time.perf_counter() - t2
    loops = None
    if case.steps:
        loops = cycle_packing(case, network, result, dbar)
        summary["reversals_pa"] = list(loops.reversals)
        summary["reversals_p_star"] = [pc * to_star for pc in loops.reversals]
        summary["residual_nw"] = loops.residual_nw
        summary["timings"]["cycle_s"] = time.perf_counter() - t2
        # P* with the case's Dbar, as the drainage curve's (the cycle's own uses the network's).
        record["branches"] = [
            BranchCurve(b.direction, b.pc, b.pc * to_star, b.sw) for b in loops.branches
        ]
    record["extras"] = {}
    if case.flow.relperm_points:
        t3 = time.perf_counter()
        displacement = result if loops is None else loops
        record["extras"]["relperm"] = relperm_points(case, network, displacement)
        summary["timings"]["relperm_s"] = time.perf_counter() - t3
    if case.mechanics.chi_points:
        t3 = time.perf_counter()
        record["extras"]["chi"] = chi_points(case, network, result)
        summary["timings"]["chi_s"] = time.perf_counter() - t3
    return record


def relperm_points(case: Case, network, displacement) -> np.ndarray:
    """(K, 5) columns branch, pc_pa, sw, kr_w, kr_nw of a run's drainage or cycle,
    at the case's number of points a branch."""
    from tetrapore.flow import relative_permeability

    kr = relative_permeability(
        network, displacement, axis=case.flow.axis, max_points=case.flow.relperm_points,
        threads=1,
    )  # fmt: skip
    return np.column_stack([kr.branch, kr.pc, kr.sw, kr.kr_w, kr.kr_nw])


def chi_points(case: Case, network, drainage) -> np.ndarray:
    """(K, 4) columns pc_pa, sw, chi, a_nw_per_m of a run's primary drainage at
    the case's number of points, spread evenly over its recorded points."""
    from tetrapore.mechanics import capillary_path

    pc = np.asarray(drainage.pc)
    pick = np.unique(np.linspace(0, len(pc) - 1, case.mechanics.chi_points).round().astype(int))
    path = capillary_path(network, drainage, pc[pick], threads=1)
    return np.column_stack([path.pc, path.sw, path.chi, path.a_nw["total"]])


#: The extra per-run curves: name -> (file, header, columns), and whether a case has each.
EXTRAS = {
    "relperm": ("relperm.csv", "branch,pc_pa,sw,kr_w,kr_nw", 5),
    "chi": ("chi.csv", "pc_pa,sw,chi,a_nw_per_m", 4),
}


def case_extras(case: Case) -> tuple:
    """Names of the extra per-run curves (`EXTRAS`) the case computes."""
    on = {"relperm": case.flow.relperm_points, "chi": case.mechanics.chi_points}
    return tuple(name for name in EXTRAS if on[name])


def _finite(x: float):
    return float(x) if np.isfinite(x) else None


@dataclass(frozen=True, eq=False)
class BranchCurve:
    """One branch of a run's cycle: "drainage" or "imbibition", and its curve
    pc (Pa), p_star, sw from its start to its reversal."""

    direction: str
    pc: np.ndarray
    p_star: np.ndarray
    sw: np.ndarray


@dataclass(frozen=True)
class RunRecord:
    """One finished run: its summary (dict), curve columns pc (Pa), p_star, sw
    of its drainage and, with steps, the branches (`BranchCurve`) of its cycle."""

    summary: dict
    pc: np.ndarray
    p_star: np.ndarray
    sw: np.ndarray
    branches: tuple = ()
    #: The extra curves of the case (`EXTRAS`), name -> array.
    extras: dict = field(default_factory=dict)

    @property
    def relperm(self) -> np.ndarray | None:
        """(K, 5) branch, pc_pa, sw, kr_w, kr_nw, or None."""
        return self.extras.get("relperm")

    @property
    def chi(self) -> np.ndarray | None:
        """(K, 4) pc_pa, sw, chi, a_nw_per_m along the primary drainage, or None."""
        return self.extras.get("chi")

    @property
    def index(self) -> int:
        return int(self.summary["index"])


def run_dir(out: Path, index: int) -> Path:
    return Path(out) / "runs" / f"run_{index:04d}"


def _save_run(out: Path, record: dict) -> RunRecord:
    """Write a run's files, each whole or not at all, the summary last with the
    checksums and row count of the others (how a resume tells a damaged run)."""
    from tetrapore.packing import Packing

    s = record["summary"]
    folder = run_dir(out, s["index"])
    folder.mkdir(parents=True, exist_ok=True)
    if record["curve"] is None:
        _write_json(folder / "summary.json", s)
        return RunRecord(s, np.empty(0), np.empty(0), np.empty(0))
    centres, radii, box, meta, periodic = record["packing"]
    Packing(centres, radii, box, metadata=meta, periodic=periodic).save(folder / "packing.txt")
    curve = record["curve"]
    with atomic_path(folder / "curve.csv") as tmp:
        np.savetxt(tmp, curve, delimiter=",", header=CURVE_HEADER, comments="", fmt="%.17g")
    files = {
        "packing.txt": {"sha256": sha256(folder / "packing.txt")},
        "curve.csv": {"sha256": sha256(folder / "curve.csv"), "rows": len(curve)},
    }
    branches = tuple(record.get("branches", ()))
    if branches:
        with atomic_path(folder / "branches.csv") as tmp:
            write_curve_csv(tmp, _branch_columns(branches))
        rows = sum(len(b.pc) for b in branches)
        files["branches.csv"] = {"sha256": sha256(folder / "branches.csv"), "rows": rows}
    extras = record.get("extras", {})
    for name, values in extras.items():
        file, header, _ = EXTRAS[name]
        with atomic_path(folder / file) as tmp:
            np.savetxt(tmp, values, delimiter=",", header=header, comments="", fmt="%.17g")
        files[file] = {"sha256": sha256(folder / file), "rows": len(values)}
    s = {**s, "files": files}
    _write_json(folder / "summary.json", s)
    return RunRecord(
        s, curve[:, 0].copy(), curve[:, 1].copy(), curve[:, 2].copy(), branches, dict(extras)
    )


CURVE_HEADER = "pc_pa,p_star,sw"
#: Columns of a run's branches.csv, those of `CycleResult.to_csv`.
BRANCH_COLUMNS = ("branch", "direction", "pc_pa", "p_star", "sw")


def _branch_columns(branches) -> dict:
    index = [k for k, b in enumerate(branches) for _ in b.pc]
    joined = {c: np.concatenate([getattr(b, c) for b in branches]) for c in ("pc", "p_star", "sw")}
    return {
        "branch": index,
        "direction": [branches[k].direction for k in index],
        "pc_pa": joined["pc"],
        "p_star": joined["p_star"],
        "sw": joined["sw"],
    }


def _read_branches(path: Path, count: int) -> tuple:
    """The `count` branches of a run's branches.csv; `DamagedRun` if it does not hold them."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows or tuple(rows[0]) != BRANCH_COLUMNS:
        raise DamagedRun(f"{path} does not start with the header {','.join(BRANCH_COLUMNS)}")
    try:
        index = np.array([int(r[0]) for r in rows[1:]])
        values = np.array([[float(x) for x in r[2:]] for r in rows[1:]]).reshape(-1, 3)
    except (ValueError, IndexError):
        raise DamagedRun(f"{path} has a row that is not branch,direction,pc,p_star,sw") from None
    branches = []
    for k in range(count):
        rows_k = np.flatnonzero(index == k)
        direction = "drainage" if k % 2 == 0 else "imbibition"
        if rows_k.size == 0 or any(rows[1 + i][1] != direction for i in rows_k):
            raise DamagedRun(f"{path} lacks branch {k} ({direction})")
        pc, p_star, sw = values[rows_k].T
        branches.append(BranchCurve(direction, pc, p_star, sw))
    return tuple(branches)


def _write_json(path: Path, data: dict) -> None:
    with atomic_path(path) as tmp:  # a run is done only when its summary exists whole
        tmp.write_text(json.dumps(data, indent=2))


class DamagedRun(Exception):
    """A run folder whose files do not match its summary; the message says which."""


def _load_run(folder: Path, key: str, n_branches: int = 0, extras=()) -> RunRecord | None:
    """The finished run in `folder`, None if there is none.

    `n_branches` is the number of branches of the case's cycle (0 without
    steps); `extras`, the names of the case's extra curves (`EXTRAS`).
    Raises `DamagedRun` (to be recomputed) for a summary that is not valid
    JSON or files that are missing or differ from the checksums and row
    counts of the summary, and `ValueError` for a run of another case or of
    another revision of the model (`tetrapore._model`).
    """
    path = folder / "summary.json"
    if not path.is_file():
        return None
    try:
        s = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise DamagedRun(f"{path} is not valid JSON ({exc})") from None
    if not isinstance(s, dict):
        raise DamagedRun(f"{path} is not a run summary")
    if s.get("case_key") != key:
        raise ValueError(
            f"{folder} holds a run of another case; give another output folder or delete it"
        )
    revision = s.get("model_revision", 1)  # runs from before the field: revision 1
    if revision != MODEL_REVISION:
        raise ValueError(
            f"{folder} holds a run of this case made by revision {revision} of tetrapore's model "
            f"(now {MODEL_REVISION}), whose numbers differ; give another output folder or "
            "delete it to compute it again"
        )
    if "failed" in s:
        return RunRecord(s, np.empty(0), np.empty(0), np.empty(0))
    files = s.get("files")
    names = {"packing.txt", "curve.csv"} | ({"branches.csv"} if n_branches else set())
    names |= {EXTRAS[name][0] for name in extras}
    if not isinstance(files, dict) or set(files) != names:
        raise DamagedRun(f"{path} lists no checksums of the run's files")
    for name, want in files.items():
        f = folder / name
        if not f.is_file():
            raise DamagedRun(f"{f} is missing")
        if not isinstance(want, dict) or sha256(f) != want.get("sha256"):
            raise DamagedRun(f"{f} differs from the checksum in {path.name} (changed or cut)")
    curve = np.loadtxt(folder / "curve.csv", delimiter=",", skiprows=1, ndmin=2)
    if curve.shape != (files["curve.csv"].get("rows"), 3):
        raise DamagedRun(
            f"{folder / 'curve.csv'} has {curve.shape[0]} rows, the summary says "
            f"{files['curve.csv'].get('rows')}"
        )
    branches = _read_branches(folder / "branches.csv", n_branches) if n_branches else ()
    if sum(len(b.pc) for b in branches) != files.get("branches.csv", {}).get("rows", 0):
        raise DamagedRun(
            f"{folder / 'branches.csv'} has other rows than the {n_branches} branches the "
            "summary says"
        )
    loaded = {}
    for name in extras:
        file, _, columns = EXTRAS[name]
        values = np.loadtxt(folder / file, delimiter=",", skiprows=1, ndmin=2)
        if values.shape != (files[file].get("rows"), columns):
            raise DamagedRun(
                f"{folder / file} has {values.shape[0]} rows, the summary says "
                f"{files[file].get('rows')}"
            )
        loaded[name] = values
    return RunRecord(s, curve[:, 0], curve[:, 1], curve[:, 2], branches, loaded)


def _check_out(out: Path, case: Case) -> None:
    """Check, before writing anything, that `out` is this case's folder or a new one."""
    from tetrapore._files import writable_folder

    record = out / "case.json"
    if record.exists():
        try:
            previous = Case.from_dict(json.loads(record.read_text()))
        except (ValueError, UnicodeDecodeError) as exc:
            raise ValueError(
                f"{record} is not a readable case ({exc}); give another output folder, or "
                "delete the file if the folder is this case's"
            ) from None
        if case_key(previous) != case_key(case):
            raise ValueError(
                f"{out} holds the runs of another case ({previous.name!r}); give another "
                "output folder (-o) or delete that one"
            )
    writable_folder(out, missing_ok=True)


def ensemble(
    case,
    runs: int | None = None,
    workers: int | None = None,
    scheduler=None,
    out="results/ensemble",
    *,
    progress: bool = True,
) -> EnsembleResult:
    """Run (or finish) the ensemble of a case.

    Parameters
    ----------
    case : Case, dict or path
        The case (a `Case`, a dictionary laid out like the TOML file, or a
        TOML path).
    runs : int, optional
        Number of runs (default ``case.runs``); runs 0 .. runs-1 are made.
    workers : int, optional
        Local worker processes (default: all cores). Ignored with `scheduler`.
    scheduler : str or dask.distributed.Client, optional
        A Dask scheduler address (``"tcp://host:8786"``) or a Client: the runs
        go to that cluster (dask-jobqueue gives one on Slurm or PBS).
    out : path
        Output folder; finished runs found there are reused.
    progress : bool
        Show runs done and the time left.

    Returns
    -------
    EnsembleResult
    """
    if not isinstance(case, Case):
        case = (
            Case.from_toml(case) if isinstance(case, (str, os.PathLike)) else Case.from_dict(case)
        )
    runs = case.runs if runs is None else int(runs)
    if runs < 1:
        raise ValueError(f"runs must be >= 1, got {runs}")
    if runs > 1 and case.packing.file is not None:
        raise CaseError(f"{runs} runs: {RUNS_WITH_FILE}")
    if workers is not None and (isinstance(workers, bool) or int(workers) < 1):
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
    out = Path(out)
    n_workers = 1 if scheduler is not None else min(workers or _cores(), runs)
    plan = check_ensemble(case, runs, n_workers, out)
    _check_out(out, case)
    key = case_key(case)
    done, damaged = {}, {}
    for i in range(runs):  # read only: a run of another case stops us before any write
        try:
            rec = _load_run(
                run_dir(out, i),
                key,
                len(case.steps) + 1 if case.steps else 0,
                extras=case_extras(case),
            )
        except DamagedRun as exc:
            damaged[i] = str(exc)
            continue
        if rec is not None:
            done[i] = rec
    out.mkdir(parents=True, exist_ok=True)
    _write_json(out / "case.json", case.to_dict())
    for i in damaged:
        (run_dir(out, i) / "summary.json").unlink()  # not done until recomputed
    todo = [i for i in range(runs) if i not in done]
    if progress:
        for why in damaged.values():
            print(f"ensemble: recomputing a damaged run: {why}", file=sys.stderr)
        if todo:
            print(
                f"ensemble: {len(todo)} runs of about {plan['spheres']:,} spheres to compute, "
                f"about {plan['duration']} on {n_workers} workers",
                file=sys.stderr,
            )
    bar = _Bar(runs, len(done), progress)
    case_dict = case.to_dict()
    try:
        if todo:
            if scheduler is not None:
                _on_dask(scheduler, case_dict, todo, out, done, bar)
            else:
                _on_processes(workers, case_dict, todo, out, done, bar)
    finally:
        bar.close()
    result = EnsembleResult(
        case, [done[i] for i in range(runs)], out, reused=runs - len(todo), damaged=damaged
    )
    result.save()
    return result


def _ignore_sigint():
    # Ctrl-C is the parent's to handle: it terminates the workers itself.
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _run_star(job):
    return run_one(*job)


def _cores() -> int:
    return len(os.sched_getaffinity(0))


def _on_processes(workers, case_dict, todo, out, done, bar):
    workers = min(workers or _cores(), len(todo))
    if workers == 1:
        for i in todo:
            done[i] = _save_run(out, run_one(case_dict, i))
            bar.update()
        return
    # spawn: a fresh interpreter per worker, no inherited threads or locks.
    pool = get_context("spawn").Pool(workers, initializer=_ignore_sigint)
    try:
        for record in pool.imap_unordered(_run_star, [(case_dict, i) for i in todo]):
            rec = _save_run(out, record)
            done[rec.index] = rec
            bar.update()
        pool.close()
    except BaseException:
        pool.terminate()  # runs under way are lost, finished ones are saved
        raise
    finally:
        pool.join()


def _on_dask(scheduler, case_dict, todo, out, done, bar):
    from dask.distributed import Client, as_completed

    client = scheduler if isinstance(scheduler, Client) else Client(scheduler)
    try:
        futures = [client.submit(run_one, case_dict, i, pure=False) for i in todo]
        try:
            for f in as_completed(futures):
                rec = _save_run(out, f.result())
                done[rec.index] = rec
                bar.update()
        except BaseException:
            client.cancel(futures)
            raise
    finally:
        if client is not scheduler:
            client.close()


class _Bar:
    """Runs done and time left: tqdm when installed, else a line on stderr."""

    def __init__(self, total, initial, enabled):
        self.bar = None
        self.total, self.n, self.start, self.first = total, initial, time.time(), initial
        self.enabled = enabled and initial < total
        if self.enabled:
            try:
                from tqdm import tqdm

                self.bar = tqdm(total=total, initial=initial, unit="run", desc="ensemble")
            except ImportError:
                pass

    def update(self):
        self.n += 1
        if self.bar is not None:
            self.bar.update()
        elif self.enabled:
            rate = (time.time() - self.start) / max(1, self.n - self.first)
            left = rate * (self.total - self.n)
            print(
                f"ensemble: {self.n}/{self.total} runs, about {left:.0f} s left",
                file=sys.stderr,
                flush=True,
            )

    def close(self):
        if self.bar is not None:
            self.bar.close()


def _mean_on_sw_grid(runs, sw_grid=None):
    """Mean and standard deviation over runs of curves given at points of Sw.

    `runs`: one (sw, y1, y2, ...) a run. Each y is interpolated linearly in Sw
    on `sw_grid` (default 101 points in [0, 1]; points of equal Sw in their
    order along the path); kept are the grid points within every run's range.
    Returns (grid kept, [(mean, std) of each y]).
    """
    grid = np.linspace(0.0, 1.0, 101) if sw_grid is None else np.asarray(sw_grid, float)
    values = []
    for sw, *ys in runs:
        order = np.argsort(sw, kind="stable")
        values.append(
            [np.interp(grid, sw[order], y[order], left=np.nan, right=np.nan) for y in ys]
        )
    values = np.asarray(values)  # (runs, ys, grid)
    keep = np.isfinite(values).all(axis=(0, 1))
    kept = values[:, :, keep]
    return grid[keep], [(kept[:, j].mean(0), kept[:, j].std(0)) for j in range(kept.shape[1])]


class EnsembleResult:
    """The runs of an ensemble and their aggregate.

    Attributes
    ----------
    case : Case
    runs : list of RunRecord
        The runs that finished, in run order; the aggregate is over these.
    failed : list of RunRecord
        Runs whose packing could not be made (``summary["failed"]`` says why).
    out : Path
        The output folder.
    reused : int
        Runs found finished in `out` and not recomputed.
    damaged : dict
        Runs found damaged in `out` (run index -> what was wrong), recomputed.
    """

    def __init__(self, case: Case, runs: list, out: Path, reused: int = 0, damaged=None):
        self.case, self.out, self.reused = case, Path(out), reused
        self.damaged = dict(damaged or {})
        self.runs = [r for r in runs if "failed" not in r.summary]
        self.failed = [r for r in runs if "failed" in r.summary]
        if not self.runs:
            raise ValueError(
                f"every run of {case.name} failed; the first: {self.failed[0].summary['failed']}"
            )

    @property
    def points(self) -> np.ndarray:
        """(K, 3): run index, Sw, P* of every recorded equilibrium of every run."""
        return np.vstack(
            [np.column_stack([np.full(len(r.sw), r.index), r.sw, r.p_star]) for r in self.runs]
        )

    @property
    def p_star_grid(self) -> np.ndarray:
        start, stop, num = self.case.p_star_grid
        return np.linspace(start, stop, int(num))

    def mean_curve(self):
        """(grid, mean Sw, standard deviation of Sw) over the runs, on the case's P* grid."""
        from tetrapore.results.figures import mean_curve

        return mean_curve([(r.sw, r.p_star) for r in self.runs], self.p_star_grid)

    def plot(self, ax=None, experiment_csv=None):
        """The paper's figure 5: every run's (Sw, P*) points and the mean curve
        with one standard deviation, an experimental curve overlaid when
        `experiment_csv` (columns sw, p_star) is given. Returns the Axes."""
        from tetrapore.results.figures import plot_ensemble

        return plot_ensemble(
            [(r.sw, r.p_star) for r in self.runs],
            mean=self.mean_curve(),
            experiment_csv=experiment_csv,
            ax=ax,
        )

    def branch_curves(self) -> list:
        """Mean and spread of each branch of the cycle (empty without steps).

        Returns a list, one entry a branch in order, of (direction, p_star,
        mean Sw, standard deviation of Sw): on the points of the case's P*
        grid that lie within that branch in every run (`branch_mean_curve`).
        """
        from tetrapore.results.figures import branch_mean_curve

        out = []
        for k in range(len(self.runs[0].branches)):
            direction = self.runs[0].branches[k].direction
            curves = [(r.branches[k].sw, r.branches[k].p_star) for r in self.runs]
            falling = direction == "imbibition"
            out.append(
                (direction, *branch_mean_curve(curves, self.p_star_grid, falling=falling))
            )
        return out

    def relperm_curves(self, sw_grid=None) -> list:
        """Mean and spread of kr_w and kr_nw over the runs, one entry a branch
        (empty without ``flow.relperm_points``).

        Each run's points of a branch are interpolated linearly in Sw on
        `sw_grid` (default 101 points in [0, 1]); kept are the grid points
        within that branch in every run. Returns a list of (direction, Sw,
        mean kr_w, std kr_w, mean kr_nw, std kr_nw).
        """
        if not self.case.flow.relperm_points:
            return []
        directions = [b.direction for b in self.runs[0].branches] or ["drainage"]
        out = []
        for k, direction in enumerate(directions):
            picks = [r.relperm[r.relperm[:, 0] == k] for r in self.runs]
            sw, ((mw, sdw), (mn, sdn)) = _mean_on_sw_grid(
                [(p[:, 2], p[:, 3], p[:, 4]) for p in picks], sw_grid
            )
            out.append((direction, sw, mw, sdw, mn, sdn))
        return out

    def chi_curve(self, sw_grid=None):
        """Mean and spread of Bishop's chi and of a_nw (1/m) over the runs along the
        primary drainage, on `sw_grid` as `relperm_curves` does; None without
        ``mechanics.chi_points``. Returns (Sw, mean chi, std chi, mean a_nw, std a_nw)."""
        if not self.case.mechanics.chi_points:
            return None
        runs = []
        for r in self.runs:
            ok = np.isfinite(r.chi[:, 2])  # chi is NaN at Pc = 0
            runs.append((r.chi[ok, 1], r.chi[ok, 2], r.chi[ok, 3]))
        sw, ((mc, sdc), (ma, sda)) = _mean_on_sw_grid(runs, sw_grid)
        return sw, mc, sdc, ma, sda

    def plot_chi(self, ax=None):
        """Bishop's chi against Sw along the primary drainage: every run's points and
        the mean with one standard deviation (the line chi = Sw for reference).
        Returns the Axes."""
        from tetrapore.results.figures import plot_chi

        if not self.case.mechanics.chi_points:
            raise ValueError(f"case {self.case.name} has no mechanics.chi_points: no chi")
        return plot_chi([r.chi for r in self.runs], self.chi_curve(), ax=ax)

    def plot_relperm(self, ax=None):
        """kr_w and kr_nw against Sw: every run's points, and the mean of each
        branch with one standard deviation. Returns the Axes."""
        from tetrapore.results.figures import plot_relperm

        if not self.case.flow.relperm_points:
            raise ValueError(
                f"case {self.case.name} has no flow.relperm_points: no relative permeabilities"
            )
        return plot_relperm([r.relperm for r in self.runs], self.relperm_curves(), ax=ax)

    def plot_hysteresis(self, ax=None, experiment_csv=None):
        """The hysteresis loops: every run's branches thin, the mean of each branch
        with one standard deviation, an experimental curve (columns sw, p_star)
        overlaid when `experiment_csv` is given. Returns the Axes."""
        from tetrapore.results.figures import plot_hysteresis

        if not self.case.steps:
            raise ValueError(f"case {self.case.name} has no [[steps]]: there is no cycle to plot")
        return plot_hysteresis(
            [[(b.direction, b.sw, b.p_star) for b in r.branches] for r in self.runs],
            self.branch_curves(),
            experiment_csv=experiment_csv,
            ax=ax,
        )

    def _stat(self, key):
        v = np.array([r.summary[key] for r in self.runs if r.summary[key] is not None], float)
        return (float(v.mean()), float(v.std()), len(v)) if len(v) else (None, None, 0)

    def headline(self) -> dict:
        """Mean and spread of the breakthrough P* and of the residual Sw, and
        with steps of the residual non-wetting saturation."""
        bt, bt_sd, n_bt = self._stat("breakthrough_p_star")
        rs, rs_sd, _ = self._stat("residual_sw")
        head = {
            "runs": len(self.runs),
            "runs_with_breakthrough": n_bt,
            "breakthrough_p_star_mean": bt,
            "breakthrough_p_star_std": bt_sd,
            "residual_sw_mean": rs,
            "residual_sw_std": rs_sd,
        }
        if self.case.steps:
            head["residual_nw_mean"], head["residual_nw_std"], _ = self._stat("residual_nw")
        if self.case.flow.permeability:
            for key in ("permeability_m2", "kozeny_carman_ratio"):
                head[f"{key}_mean"], head[f"{key}_std"], _ = self._stat(key)
        return head

    def save(self) -> None:
        """Write summary.json, points.csv, mean_curve.csv, with steps
        branch_curves.csv (`branch_curves`) and with relative permeabilities
        relperm_curves.csv (`relperm_curves`) and with chi chi_curve.csv into `out`."""
        head = self.headline()
        head["case"] = self.case.name
        head["reused_runs"] = self.reused
        head["failed_runs"] = {r.index: r.summary["failed"] for r in self.failed}
        head["recomputed_damaged_runs"] = self.damaged
        _write_json(self.out / "summary.json", head)
        with atomic_path(self.out / "points.csv") as tmp, open(tmp, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["run", "sw", "p_star"])
            for i, sw, ps in self.points:
                w.writerow([int(i), repr(float(sw)), repr(float(ps))])
        grid, mean, std = self.mean_curve()
        with atomic_path(self.out / "mean_curve.csv") as tmp:
            np.savetxt(
                tmp,
                np.column_stack([grid, mean, std]),
                delimiter=",",
                header="p_star,sw_mean,sw_std",
                comments="",
                fmt="%.10g",
            )
        if self.case.steps:
            self._save_branch_curves(self.out / "branch_curves.csv")
        if self.case.mechanics.chi_points:
            sw, mc, sdc, ma, sda = self.chi_curve()
            with atomic_path(self.out / "chi_curve.csv") as tmp:
                write_curve_csv(tmp, {"sw": sw, "chi_mean": mc, "chi_std": sdc,
                                      "a_nw_mean_per_m": ma, "a_nw_std_per_m": sda})  # fmt: skip
        if self.case.flow.relperm_points:
            columns = {"branch": [], "direction": [], "sw": [], "kr_w_mean": [], "kr_w_std": [],
                       "kr_nw_mean": [], "kr_nw_std": []}  # fmt: skip
            for k, (direction, *values) in enumerate(self.relperm_curves()):
                columns["branch"] += [k] * len(values[0])
                columns["direction"] += [direction] * len(values[0])
                for name, v in zip(list(columns)[2:], values, strict=True):
                    columns[name] = np.concatenate([columns[name], v])
            with atomic_path(self.out / "relperm_curves.csv") as tmp:
                write_curve_csv(tmp, columns)

    def _save_branch_curves(self, path: Path) -> None:
        means = self.branch_curves()
        index = [k for k, m in enumerate(means) for _ in m[1]]
        columns = {"branch": index, "direction": [means[k][0] for k in index]}
        for name, c in (("p_star", 1), ("sw_mean", 2), ("sw_std", 3)):
            columns[name] = np.concatenate([m[c] for m in means])
        with atomic_path(path) as tmp:
            write_curve_csv(tmp, columns)

    def summary(self) -> str:
        h = self.headline()

        def fmt(m, s):
            return "n/a" if m is None else f"{m:.4g} +- {s:.2g}"

        bt = fmt(h["breakthrough_p_star_mean"], h["breakthrough_p_star_std"])
        lines = [
            f"ensemble {self.case.name}: {h['runs']} runs ({self.reused} reused) in {self.out}",
            f"  breakthrough P* {bt} ({h['runs_with_breakthrough']} runs broke through)",
            f"  residual Sw {fmt(h['residual_sw_mean'], h['residual_sw_std'])}",
        ]
        if self.case.steps:
            nw = fmt(h["residual_nw_mean"], h["residual_nw_std"])
            lines.append(f"  residual non-wetting saturation {nw} (end of the first imbibition)")
        if self.case.flow.permeability:
            k = fmt(h["permeability_m2_mean"], h["permeability_m2_std"])
            kc = fmt(h["kozeny_carman_ratio_mean"], h["kozeny_carman_ratio_std"])
            lines.append(
                f"  permeability k ({self.case.flow.axis}) {k} m^2, k / Kozeny-Carman {kc}"
            )
        if self.damaged:
            runs = ", ".join(f"run {i}" for i in sorted(self.damaged))
            lines.append(f"  {len(self.damaged)} damaged runs recomputed: {runs}")
        if self.failed:
            lines.append(
                f"  {len(self.failed)} runs failed, e.g. run {self.failed[0].index}: "
                f"{self.failed[0].summary['failed']}"
            )
        return "\n".join(lines)
