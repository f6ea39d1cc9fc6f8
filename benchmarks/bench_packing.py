"""Benchmark of the packing generators: wall time, steps, peak memory, and REFD vs fast.

Usage:

- ``python benchmarks/bench_packing.py [--method fast|refd] [--target P] [--periodic AXES] [N ...]``
  (default: 800, fast): culligan2004; N <= 1000 aim at box porosity 0.34
  (the paper's value, which the walls of so small a box make unreachable:
  the run then reports the porosity it could reach) and 0.41, larger runs at
  0.40, or all at P; ``--periodic xyz`` (or xy...) makes the box periodic there.
- ``python benchmarks/bench_packing.py --compare SEEDS``: the paper's case
  (culligan2004, 7 mm box, box porosity 0.41, start friction 0.5, one thread)
  by both methods for seeds 0 .. SEEDS-1: time, porosities of box and inner
  window, coordination, largest overlap, unbalanced force, mass fractions.

Peak memory is the process's maximum resident set (resource.getrusage), so
run one N a process for a clean figure.
"""

from __future__ import annotations

import platform
import resource
import sys
import time

import numpy as np

import tetrapore as tp


def bench(n: int, porosity: float, method: str, threads: int = 0, periodic: str = "") -> dict:
    t0 = time.perf_counter()
    try:
        p = tp.generate_packing(
            tp.culligan2004, porosity, n=n, seed=0, threads=threads, progress=False,
            method=method, periodic=periodic or False,
        )
        rep = p.metadata["dem"]
        outcome = f"reached {rep['porosity_box']:.4f} ({rep['method']})"
    except tp.UnreachablePorosityError as exc:
        rep = exc.report or {}
        outcome = f"unreachable, reached {exc.reachable:.4f}"
    wall = time.perf_counter() - t0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # KiB -> MiB on Linux
    return {
        "n": n,
        "target": porosity,
        "outcome": outcome,
        "wall_s": wall,
        "steps": rep.get("steps"),
        "relax": rep.get("relax_iterations"),
        "window": rep.get("porosity_window"),
        "coordination": rep.get("coordination"),
        "peak_MiB": peak,
    }


def sizes(argv, method: str, target_given: float | None, periodic: str = "") -> None:
    for n in [int(a) for a in argv] or [800]:
        targets = (0.34, 0.41) if n <= 1000 else (0.40,)
        for target in targets if target_given is None else (target_given,):
            r = bench(n, target, method, periodic=periodic)
            win = f"{r['window']:.4f}" if r["window"] is not None else "-"
            z = f"{r['coordination']:.3f}" if r["coordination"] is not None else "-"
            print(
                f"| {r['n']} | {method} | {periodic or '-'} | {r['target']} | {r['outcome']} | "
                f"window {win} | coordination {z} | "
                f"{r['wall_s']:.2f} s | {r['relax']} iterations + {r['steps']} steps | "
                f"{r['peak_MiB']:.0f} MiB |",
                flush=True,
            )


def compare(seeds: int) -> None:
    print(
        "| seed | method | time | box | window | coordination | max overlap / dmin | "
        "unbalanced | mass fractions | steps |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    stats = {}
    for seed in range(seeds):
        for method in ("refd", "fast"):
            t0 = time.perf_counter()
            p = tp.generate_packing(
                tp.culligan2004,
                0.41,
                box=7e-3,
                seed=seed,
                threads=1,
                progress=False,
                start_friction=0.5,
                method=method,
            )
            wall = time.perf_counter() - t0
            rep = p.metadata["dem"]
            # The sampled diameters (with a box given the radii carry the factor s).
            frac = tp.culligan2004.mass_fractions_of(2 * p.radii / rep["growth"])
            row = [
                wall,
                rep["porosity_box"],
                rep["porosity_window"],
                rep["coordination"],
                rep["max_overlap_over_dmin"],
                rep["unbalanced_force_ratio"],
            ]
            stats.setdefault(method, []).append(row)
            print(
                f"| {seed} | {rep['method']} | {wall:.2f} s | {row[1]:.4f} | {row[2]:.4f} | "
                f"{row[3]:.3f} | {row[4]:.2e} | {row[5]:.2e} | "
                f"{', '.join(f'{f:.3f}' for f in frac)} | "
                f"{rep['relax_iterations']} + {rep['steps']} |",
                flush=True,
            )
    for method, rows in stats.items():
        a = np.array(rows)
        mean, sd = a.mean(axis=0), a.std(axis=0, ddof=1) if len(a) > 1 else 0 * a[0]
        print(
            f"| mean ± sd | {method} | "
            + " | ".join(f"{m:.4g} ± {s:.2g}" for m, s in zip(mean, sd, strict=True))
            + " | | |"
        )


def main(argv) -> None:
    print(f"# {platform.processor() or platform.machine()}, Python {platform.python_version()}")
    if argv[:1] == ["--compare"]:
        compare(int(argv[1]) if len(argv) > 1 else 5)
        return
    method, target = "fast", None
    if argv[:1] == ["--method"]:
        method, argv = argv[1], argv[2:]
    if argv[:1] == ["--target"]:
        target, argv = float(argv[1]), argv[2:]
    periodic = ""
    if argv[:1] == ["--periodic"]:
        periodic, argv = argv[1], argv[2:]
    sizes(argv, method, target, periodic)


if __name__ == "__main__":
    main(sys.argv[1:])
