"""Benchmark: drainage coupled with the DEM (issue 11 part 3) on the paper's case.

The packing of run 0 of the culligan2004 case (about 910 spheres in a 7 mm
box, box porosity 0.41), drained with the case's fluids, sides and window in
100 uniform Pc steps (up to the last invasion of the uncoupled drainage) by
`tetrapore.coupled_drainage`, each configuration in its own process: fixed
walls at the generator's stiffness (the column of the experiment), servo
walls at 1 kPa net stress, soft grains (E = 1e6 Pa) with fixed walls, and
grains too stiff to move (E = 1e25 Pa: the uncoupled drainage), and the
event mode (one Haines jump a step) with fixed and servo walls. Writes
benchmarks/results/coupled.md.

    .venv/bin/python benchmarks/bench_coupled.py [--steps 100] [--threads 2]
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

CONFIGS = {
    "fixed, E 1e8": {"stiffness": 1e8},
    "servo 1 kPa, E 1e8": {"stiffness": 1e8, "confining_stress": 1e3},
    "fixed, E 1e6": {"stiffness": 1e6},
    "stiff, E 1e25": {"stiffness": 1e25},
    "events: fixed, E 1e8": {"stiffness": 1e8, "pc_steps": "events"},
    "events: servo 1 kPa, E 1e8": {"stiffness": 1e8, "confining_stress": 1e3, "pc_steps": "events"},
}


def one(name: str, steps: int, threads: int) -> dict:
    import math

    import tetrapore as tp
    from tetrapore.case import Case
    from tetrapore.ensembles.runner import make_packing

    case = Case.from_toml(Path(tp.__file__).parent / "cases" / "culligan2004.toml")
    packing, _ = make_packing(case, 0)
    d = case.drainage
    options = dict(CONFIGS[name])
    t = time.perf_counter()
    r = tp.coupled_drainage(
        packing,
        options.pop("pc_steps", steps),
        sigma=d.sigma,
        theta=math.radians(d.theta_deg),
        sides=d.sides,
        window=case.window(packing.box),
        threads=threads,
        progress=False,
        **options,
    )
    total = time.perf_counter() - t
    strain = r.volumetric_strain
    return {
        "config": name,
        "spheres": packing.n,
        "steps": len(r),
        "seconds": total,
        "timings": r.timings,
        "dem_steps": int(r.dem_steps.sum()),
        "moved": int((r.dem_steps > 0).sum()),
        "sw_end": float(r.sw[-1]),
        "pc_end": float(r.pc[-1]),
        "strain_measure": "box" if r.settings["walls"] == "servo" else "fit",
        "strain_min": float(strain.min()),
        "strain_end": float(strain[-1]),
        "max_unbalanced": float(r.unbalanced.max()),
        "peak_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=100)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--one", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.one:
        print(json.dumps(one(args.one, args.steps, args.threads)))
        return
    rows = []
    for name in CONFIGS:
        out = subprocess.run(
            [sys.executable, __file__, "--one", name, "--steps", str(args.steps),
             "--threads", str(args.threads)],
            check=True, capture_output=True, text=True,
        )
        rows.append(json.loads(out.stdout.strip().splitlines()[-1]))
        print(rows[-1], file=sys.stderr)
    write_report(rows, args)


def write_report(rows, args) -> None:
    load = os.getloadavg()
    lines = [
        "# Coupled drainage benchmark (issue 11 part 3)",
        "",
        f"Machine: {platform.node()}, {platform.machine()}, {os.cpu_count()} cores shared with "
        f"other developers (load average {load[0]:.1f} at the end), Python "
        f"{platform.python_version()}. Threads: {args.threads}.",
        f"Command: `.venv/bin/python benchmarks/bench_coupled.py --steps {args.steps} "
        f"--threads {args.threads}`",
        "",
        "Packing: run 0 of the culligan2004 case (seed 0, 7 mm box, box porosity 0.41); its "
        "fluids, open sides and 5 mm window; "
        f"{args.steps} uniform Pc steps ({args.steps + 1} equilibria with Pc = 0) up to the "
        "last invasion of the uncoupled drainage of the reference packing. Time: the whole "
        "`coupled_drainage` call (reference relaxation, and per step: drainage, loads, "
        "relaxation, network rebuild and carry-over).",
        "",
        "| walls, stiffness | spheres | steps | total s | relax s | network s | loads s | "
        "drainage s | DEM steps | steps that moved | Pc end (Pa) | Sw end | strain | "
        "strain min | strain end | max unbalanced | peak MiB |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        t = r["timings"]
        lines.append(
            f"| {r['config']} | {r['spheres']} | {r['steps']} | {r['seconds']:.1f} | "
            f"{t['relax_s']:.1f} | {t['network_s']:.1f} | {t['loads_s']:.1f} | "
            f"{t['drainage_s']:.1f} | {r['dem_steps']} | {r['moved']} | {r['pc_end']:.1f} | "
            f"{r['sw_end']:.4f} | {r['strain_measure']} | {r['strain_min']:.3e} | "
            f"{r['strain_end']:.3e} | {r['max_unbalanced']:.2e} | {r['peak_mib']:.0f} |"
        )
    worst = max(r["seconds"] for r in rows)
    lines += [
        "",
        "Target of the issue: the coupled loop of the paper's case (every Haines jump, or 100 "
        f"Pc steps) in under 2 minutes; the slowest configuration here took {worst:.1f} s.",
        "",
        "Notes.",
        "- steps counts the equilibria (Pc = 0 and the Pc steps, or the jumps in event mode). "
        "strain: the box's with servo walls, the fitted grain strain with fixed walls "
        "(docs/model.md).",
        "- The loads (`capillary_loads`: pressure kernel, menisci, the rings' edge sort of each "
        "new network) cost about 0.1 s a step and dominate; a relaxation that moves the grains "
        "costs a few hundred to a few thousand DEM steps (about 0.2 ms a step here), more with "
        "servo walls, which follow the rising total stress Pc + s.",
        "- At E = 1e8 Pa the generator's pre-stress (about 15 kPa on the walls) dwarfs the "
        "capillary stresses (about 1 kPa): strains of a few 1e-5. Grains too stiff to move "
        "never step: the run is the uncoupled drainage plus the loads.",
        "- events: one Haines jump a step (`pc_steps=\"events\"`), as many steps as the "
        "drainage has jumps, some at an unchanged Pc when the moved grains open a throat.",
        "",
    ]
    out = Path(__file__).parent / "results" / "coupled.md"
    out.write_text("\n".join(lines))
    print(out)


if __name__ == "__main__":
    main()
