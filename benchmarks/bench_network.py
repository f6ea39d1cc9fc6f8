"""Benchmark: pore network of dense random polydisperse packings (1e4, 1e5, 1e6 spheres).

Times triangulation, pore geometry and throats (MS-P) separately and records
wall time and peak memory (each size in its own process, so that the peak is
its own) to benchmarks/results/network.md.

    .venv/bin/python benchmarks/bench_network.py [--sizes 10000 100000 1000000] [--threads 2]
        [--periodic xy] [--out FILE]

The packings are face-centred cubic sites jittered by 10 % of the spacing,
with radii uniform in [0.6, 1.0] of half the nearest-neighbour distance
(porosity about 0.55 to 0.6, 6.4 to 6.6 cells a sphere like DEM packings);
DEM packings of 1e6 spheres take too long to make for a benchmark of the network.
With ``--periodic``, the box wraps along those axes (ghost copies, no walls).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import time
from pathlib import Path

import numpy as np


def dense_packing(n: int, seed: int = 0, periodic: str = ""):
    from scipy.spatial import cKDTree

    import tetrapore as tp

    rng = np.random.default_rng(seed)
    cells = max(1, round((n / 4) ** (1 / 3)))
    a = 1.0e-3  # cubic cell side (m)
    side = cells * a
    base = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]])
    g = np.stack(np.meshgrid(*[np.arange(cells)] * 3, indexing="ij"), -1).reshape(-1, 1, 3)
    c = ((g + base).reshape(-1, 3) + 0.25) * a
    c += rng.uniform(-0.1, 0.1, c.shape) * a / np.sqrt(2)
    wrap = np.array(["xyz"[k] in periodic for k in range(3)])
    c = np.where(wrap, np.mod(c, side), c)
    d = cKDTree(c, boxsize=np.where(wrap, side, 4 * side)).query(c, 2)[0][:, 1]
    r = 0.5 * d * rng.uniform(0.6, 1.0, len(c))
    box = np.array([[0, 0, 0], [side] * 3])
    if not wrap.all():
        r = np.minimum(r, np.minimum(c - box[0], box[1] - c)[:, ~wrap].min(1))
    return tp.Packing(c, r, box, periodic=periodic or False)


def one(n: int, threads: int, periodic: str = "") -> dict:
    import tetrapore as tp

    t = time.perf_counter()
    packing = dense_packing(n, periodic=periodic)
    made = time.perf_counter() - t
    t = time.perf_counter()
    net = tp.PoreNetwork.from_packing(packing, threads=threads)
    total = time.perf_counter() - t
    return {
        "spheres": packing.n,
        "pores": net.n_pores,
        "throats": net.n_throats,
        "packing_s": made,
        **net.timings,
        "network_s": total,
        "peak_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
    }


def rows_in_subprocesses(script: str, sizes, threads: int, extra=()) -> list[dict]:
    """`script --one N --threads T *extra` for each size, each in a fresh process (so
    that its peak memory is its own); the JSON row each prints last, printed as it comes."""
    rows = []
    for n in sizes:
        res = subprocess.run(
            [sys.executable, script, "--one", str(n), "--threads", str(threads), *extra],
            capture_output=True,
            text=True,
            check=True,
        )
        rows.append(json.loads(res.stdout.strip().splitlines()[-1]))
        print(rows[-1], flush=True)
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[10_000, 100_000, 1_000_000])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--periodic", default="", help="periodic axes, e.g. xy (default: walls)")
    ap.add_argument("--one", type=int, help=argparse.SUPPRESS)
    ap.add_argument("--out", default=str(Path(__file__).parent / "results" / "network.md"))
    args = ap.parse_args()
    if args.one:
        print(json.dumps(one(args.one, args.threads, args.periodic)))
        return
    extra = ["--periodic", args.periodic] if args.periodic else []
    rows = rows_in_subprocesses(__file__, args.sizes, args.threads, extra)
    cpu = platform.processor() or platform.machine()
    sizes = " ".join(map(str, args.sizes))
    cores = len(os.sched_getaffinity(0))
    lines = [
        "# Network benchmark",
        "",
        f"Machine: {platform.node()}, {cpu}, {cores} cores, "
        f"Python {platform.python_version()}. Threads: {args.threads}.",
        f"Command: `.venv/bin/python benchmarks/bench_network.py --sizes {sizes} "
        f"--threads {args.threads}{' --periodic ' + args.periodic if args.periodic else ''}`",
        "",
        "| spheres | pores | throats | triangulation s | pore geometry s | throats (MS-P) s "
        "| network total s | peak MiB |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['spheres']} | {r['pores']} | {r['throats']} | {r['triangulation_s']:.2f} "
            f"| {r['pores_s']:.2f} | {r['throats_s']:.2f} | {r['network_s']:.2f} "
            f"| {r['peak_mib']:.0f} |"
        )
    Path(args.out).write_text("\n".join(lines) + "\n")
    print(f"written to {args.out}")


if __name__ == "__main__":
    main()
