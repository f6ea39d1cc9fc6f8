"""Benchmark: capillary forces and stress on the grains (issue 11) at 1e4, 1e5, 1e6 spheres.

For each size, in its own process (so that the peak memory is its own): the
packing of bench_network (`dense_packing`: jittered fcc sites, radii 0.6 to
1.0 of half the nearest distance), its network, a continuous primary drainage
(water-air, theta = 0), then `tetrapore.capillary_forces` at the median Pc of
the drainage curve: pressure loads (C++), menisci, pendular rings, stress,
chi and a_nw. Writes benchmarks/results/mechanics.md.

    .venv/bin/python benchmarks/bench_mechanics.py [--sizes 10000 100000 1000000] [--threads 2]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from bench_network import dense_packing, rows_in_subprocesses


def one(n: int, threads: int) -> dict:
    import tetrapore as tp
    from tetrapore import _core

    packing = dense_packing(n)
    net = tp.PoreNetwork.from_packing(packing, threads=threads, progress=False)
    result = tp.drainage(net, sigma=0.0728)
    pc = float(np.median(result.pc))
    state = result.state_at(pc)
    pressure = np.nan_to_num(result.phase_pressure(pc, state))
    box = np.ascontiguousarray(packing.box)
    t = time.perf_counter()
    _core.pore_geometry(packing.centres, packing.radii, box, net.pore_vertices, threads)
    geometry = time.perf_counter() - t
    t = time.perf_counter()
    _core.pressure_loads(
        packing.centres,
        packing.radii,
        box,
        net.pore_vertices,
        net.pore_neighbours,
        pressure,
        threads,
    )
    kernel = time.perf_counter() - t
    load = os.getloadavg()[0]
    t, cpu = time.perf_counter(), time.process_time()
    forces = tp.capillary_forces(net, result, pc, threads=threads)
    total, cpu = time.perf_counter() - t, time.process_time() - cpu
    return {
        "spheres": packing.n,
        "pores": net.n_pores,
        "pc": pc,
        "sw": forces.sw,
        "chi": forces.chi,
        "menisci": len(forces.meniscus_throat),
        "rings": len(forces.ring_pairs),
        "geometry_s": geometry,
        "kernel_s": kernel,
        "forces_s": total,
        "forces_cpu_s": cpu,
        "load": load,
        "net_force_rel": float(
            np.linalg.norm(forces.net_force) / np.abs(forces.sphere_force).sum()
        ),
        "peak_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[10_000, 100_000, 1_000_000])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--one", type=int, help=argparse.SUPPRESS)
    ap.add_argument("--out", default=str(Path(__file__).parent / "results" / "mechanics.md"))
    args = ap.parse_args()
    if args.one:
        print(json.dumps(one(args.one, args.threads)))
        return
    rows = rows_in_subprocesses(__file__, args.sizes, args.threads)
    cpu = platform.processor() or platform.machine()
    sizes = " ".join(map(str, args.sizes))
    lines = [
        "# Capillary mechanics benchmark (issue 11)",
        "",
        f"Machine: {platform.node()}, {cpu}, {len(os.sched_getaffinity(0))} cores shared with "
        f"other developers, Python {platform.python_version()}. Threads: {args.threads}.",
        f"Command: `.venv/bin/python benchmarks/bench_mechanics.py --sizes {sizes} "
        f"--threads {args.threads}`",
        "",
        "Packing: bench_network's `dense_packing`; state: a continuous primary drainage "
        "(sigma 0.0728 N/m, theta 0) at the median Pc of its curve. `pressure kernel` is "
        "`_core.pressure_loads` alone; `capillary_forces` the whole call (state, pressures, "
        "kernel, menisci, rings, stress, chi, a_nw), its `CPU s` the process's CPU time "
        "over all threads. `pore geometry` is the network's own "
        "`_core.pore_geometry` on the same pores just before: a yardstick for the machine's load "
        "at that moment (it ran in 0.30 s at 1e5 and 3.46 s at 1e6 on the quiet machine, "
        "network.md); `load` the 1-minute load average just before the call. Peak: the "
        "process's, with the network and the drainage.",
        "",
        "| spheres | pores | Pc (Pa) | Sw | chi | menisci | rings | pore geometry s "
        "| pressure kernel s | capillary_forces s | CPU s | load | net force / sum abs "
        "| peak MiB |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['spheres']} | {r['pores']} | {r['pc']:.1f} | {r['sw']:.3f} | {r['chi']:.3f} "
            f"| {r['menisci']} | {r['rings']} | {r['geometry_s']:.2f} | {r['kernel_s']:.2f} "
            f"| {r['forces_s']:.2f} | {r['forces_cpu_s']:.2f} | {r['load']:.1f} "
            f"| {r['net_force_rel']:.1e} | {r['peak_mib']:.0f} |"
        )
    Path(args.out).write_text("\n".join(lines) + "\n")
    print(f"written to {args.out}")


if __name__ == "__main__":
    main()
