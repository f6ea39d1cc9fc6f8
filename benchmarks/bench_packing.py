"""Benchmark of the REFD DEM generator: wall time, steps and peak memory.

Usage: ``python benchmarks/bench_packing.py [N ...]`` (default: 800). Each N
is culligan2004; 800 spheres aim at porosity 0.34 (the paper's value, which
the walls of so small a box make unreachable: the run then reports the
porosity it could reach) and larger runs at 0.40. Peak memory is the
process's maximum resident set (resource.getrusage), so run one N a process
for a clean figure.
"""

from __future__ import annotations

import platform
import resource
import sys
import time

import tetrapore as tp


def bench(n: int, porosity: float, threads: int = 0) -> dict:
    t0 = time.perf_counter()
    try:
        p = tp.generate_packing(
            tp.culligan2004, porosity, n=n, seed=0, threads=threads, progress=False
        )
        rep = p.metadata["dem"]
        outcome = f"reached {rep['porosity_box']:.4f}"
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
        "window": rep.get("porosity_window"),
        "peak_MiB": peak,
    }


def main(argv) -> None:
    sizes = [int(a) for a in argv] or [800]
    print(f"# {platform.processor() or platform.machine()}, Python {platform.python_version()}")
    for n in sizes:
        for target in (0.34, 0.41) if n <= 1000 else (0.40,):
            r = bench(n, target)
            win = f"{r['window']:.4f}" if r["window"] is not None else "-"
            print(
                f"| {r['n']} | {r['target']} | {r['outcome']} | window {win} | "
                f"{r['wall_s']:.2f} s | {r['steps']} steps | {r['peak_MiB']:.0f} MiB |"
            )


if __name__ == "__main__":
    main(sys.argv[1:])
