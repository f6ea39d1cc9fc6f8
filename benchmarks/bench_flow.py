"""Benchmark: single-phase permeability of dense random packings' networks.

Each size runs in its own process (so that the peak memory is its own): the
network of `bench_network.dense_packing(n)`, then the conductances and the
permeability along z with each solver asked for. Records the wall time of the
conductances and of each solve (setup: assembly and solver setup; solve: the
solve, its refinements and the fluxes), the solver's iterations, true relative
residual and mass balance, the peak memory, and k, into the section of the
throat-length rule in benchmarks/results/flow.md (the rest of the file is
kept). The slow solvers run only up to SLOW_MAX spheres.

    .venv/bin/python benchmarks/bench_flow.py [--sizes 10000 100000] [--solvers amg pyamg]

With ``--relperm K``: instead, the relative-permeability curve of a primary
drainage along z (K points at most) on each size's network, written into the
"Relative permeability" section of flow.md (the rest of the file is kept).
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

sys.path.insert(0, str(Path(__file__).parent))

# Largest packings (spheres) for the slow solvers: SuperLU's fill-in on these 3D
# graphs (1 GiB at 6.4e4 pores already) and Jacobi-CG's iteration count (8000 there).
# pyamg's sequential cycle: 2.7 s an iteration at 6e6 pores.
SLOW_MAX = {"direct": 20_000, "cg": 20_000, "pyamg": 200_000}


def one(n: int, solvers: list[str], threads: int, length: str) -> dict:
    import tetrapore as tp
    from bench_network import dense_packing

    net = tp.PoreNetwork.from_packing(dense_packing(n), threads=threads, progress=False)
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    t = time.perf_counter()
    cond = tp.throat_conductances(net, length=length, threads=threads)
    row = {
        "spheres": net.packing.n,
        "pores": net.n_pores,
        "throats": net.n_throats,
        "network_mib": before,
        "conductances_s": time.perf_counter() - t,
        "solves": [],
    }
    for solver in solvers:
        if n > SLOW_MAX.get(solver, n):
            continue
        t = time.perf_counter()
        r = tp.permeability(net, "z", solver=solver, conductances=cond, threads=threads)
        row["solves"].append(
            {
                "solver": solver,
                "seconds": time.perf_counter() - t,
                "setup_s": r.solver.setup_seconds,
                "solve_s": r.solver.solve_seconds,
                "iterations": r.solver.iterations,
                "residual": r.solver.residual,
                "balance": r.mass_balance,
                "k": r.k,
            }
        )
    row["peak_mib"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    return row


def relperm(n: int, points: int, threads: int, length: str) -> dict:
    import tetrapore as tp
    from bench_network import dense_packing

    net = tp.PoreNetwork.from_packing(dense_packing(n), threads=threads, progress=False)
    t = time.perf_counter()
    d = tp.drainage(net)
    drain_s = time.perf_counter() - t
    cond = tp.throat_conductances(net, length=length, threads=threads)
    t = time.perf_counter()
    r = tp.relative_permeability(net, d, max_points=points, conductances=cond, threads=threads)
    return {
        "spheres": net.packing.n,
        "pores": net.n_pores,
        "throats": net.n_throats,
        "drainage_s": drain_s,
        "curve_s": time.perf_counter() - t,
        "timings": r.timings,
        "breakthrough_pc": d.breakthrough_pc,
        "k": r.k,
        "points": [
            [
                float(r.pc[i]),
                float(r.sw[i]),
                float(r.kr_w[i]),
                float(r.kr_nw[i]),
                int(r.iterations[i, 0]),
                int(r.iterations[i, 1]),
                float(r.seconds[i]),
            ]
            for i in range(len(r.pc))
        ],
        "peak_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
    }


def relperm_section(rows: list, args) -> list[str]:
    cpu = platform.processor() or platform.machine()
    lines = [
        f"## Relative permeability curve ({args.length} throat lengths)",
        "",
        f"Machine: {cpu}, {len(os.sched_getaffinity(0))} cores shared with other jobs (not "
        f"quiet), Python {platform.python_version()}. Threads: {args.threads}.",
        f"Command: `.venv/bin/python benchmarks/bench_flow.py --sizes "
        f"{' '.join(map(str, args.sizes))} --relperm {args.relperm} --length {args.length}`",
        "",
        "A primary drainage (continuous) along z, then `relative_permeability` at most K of "
        "its points spread evenly in Sw, solver 'auto', tol 1e-8. Per point: the state, the "
        "corner films, the wetting and the non-wetting solve (iterations: multigrid; 0 = "
        "SuperLU or nothing to solve).",
        "",
    ]
    for r in rows:
        tm = r["timings"]
        lines += [
            f"### {r['spheres']} spheres, {r['pores']} pores, {r['throats']} throats",
            "",
            f"Drainage {r['drainage_s']:.2f} s; curve {r['curve_s']:.1f} s (geometry "
            f"{tm['geometry']:.2f} s, films {tm['films']:.2f} s, solves {tm['solves']:.1f} s); "
            f"k = {r['k']:.6g} m^2; breakthrough {r['breakthrough_pc']:.6g} Pa; peak "
            f"{r['peak_mib']:.0f} MiB.",
            "",
            "| Pc (Pa) | Sw | kr_w | kr_nw | it. w | it. nw | s |",
            "|---|---|---|---|---|---|---|",
        ]
        lines += [
            f"| {pc:.6g} | {sw:.4f} | {kw:.4g} | {kn:.4g} | {iw} | {inw} | {s:.2f} |"
            for pc, sw, kw, kn, iw, inw, s in r["points"]
        ]
        lines.append("")
    return lines


def write_section(path: Path, lines: list[str]) -> None:
    """Replace (or add) the section that `lines` starts with, keeping the rest of the file."""
    old = path.read_text().splitlines() if path.exists() else []
    head = lines[0].split(" (")[0]
    start = next((i for i, s in enumerate(old) if s.startswith(head)), len(old))
    end = next((i for i in range(start + 1, len(old)) if old[i].startswith("## ")), len(old))
    path.write_text("\n".join([*old[:start], *lines, *old[end:]]).rstrip() + "\n")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[10_000, 100_000])
    ap.add_argument("--solvers", nargs="+", default=["amg", "pyamg"])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--length", choices=["dual", "centroid"], default="dual")
    ap.add_argument("--relperm", type=int, metavar="K", help="kr curve of K points instead")
    ap.add_argument("--one", type=int, help=argparse.SUPPRESS)
    ap.add_argument("--out", default=str(Path(__file__).parent / "results" / "flow.md"))
    args = ap.parse_args()
    if args.one:
        if args.relperm:
            print(json.dumps(relperm(args.one, args.relperm, args.threads, args.length)))
        else:
            print(json.dumps(one(args.one, args.solvers, args.threads, args.length)))
        return
    rows = []
    mode = ["--relperm", str(args.relperm)] if args.relperm else ["--solvers", *args.solvers]
    for n in args.sizes:
        res = subprocess.run(
            [
                sys.executable,
                __file__,
                "--one",
                str(n),
                "--threads",
                str(args.threads),
                "--length",
                args.length,
                *mode,
            ],
            capture_output=True,
            text=True,
            check=True,
        )
        rows.append(json.loads(res.stdout.strip().splitlines()[-1]))
        print(rows[-1], flush=True)
    if args.relperm:
        write_section(Path(args.out), relperm_section(rows, args))
        print(f"written to {args.out}")
        return
    write_section(Path(args.out), permeability_section(rows, args))
    print(f"written to {args.out}")


def permeability_section(rows: list, args) -> list[str]:
    cpu = platform.processor() or platform.machine()
    lines = [
        f"## Permeability along z, {args.length} throat lengths",
        "",
        f"Machine: {cpu}, {len(os.sched_getaffinity(0))} cores (shared), Python "
        f"{platform.python_version()}. Threads: {args.threads}.",
        f"Command: `.venv/bin/python benchmarks/bench_flow.py --sizes "
        f"{' '.join(map(str, args.sizes))} --solvers {' '.join(args.solvers)} "
        f"--length {args.length}`",
        "",
        "Total: the conductances and `permeability` (what the 30 s target counts; the network "
        "is not); setup: assembly of the system and the solver's setup; solve: the solve, its "
        "refinements to the mass balance and the fluxes. Residual: true ||b - A p|| / ||b||; "
        "balance: largest net flux into a free pore over Q. Peak: the whole process (network "
        "included).",
        "",
        "| spheres | pores | throats | conductances s | solver | setup s | solve s | total s "
        "| iterations | residual | balance | k (m^2) | network MiB | peak MiB |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        for s in r["solves"]:
            lines.append(
                f"| {r['spheres']} | {r['pores']} | {r['throats']} | {r['conductances_s']:.2f} "
                f"| {s['solver']} | {s['setup_s']:.2f} | {s['solve_s']:.2f} "
                f"| {r['conductances_s'] + s['seconds']:.2f} | {s['iterations']} "
                f"| {s['residual']:.2g} | {s['balance']:.2g} | {s['k']:.6g} "
                f"| {r['network_mib']:.0f} | {r['peak_mib']:.0f} |"
            )
    lines.append("")
    return lines


if __name__ == "__main__":
    main()
