"""`tetrapore couple`: primary drainage coupled with the DEM (the packing deforms)."""

from __future__ import annotations

import json
import math
import time

from tetrapore.cli import integer, number
from tetrapore.cli.drain import add_displacement_options


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "couple",
        help="drainage coupled with the DEM (Pc-Sw, strain and stress of a deforming packing)",
        description=(
            "Drain PACKING step by step while the DEM relaxes the grains under the capillary "
            "forces of each step; writes DIR/coupled.csv (one row a step), DIR/summary.json "
            "and the ParaView series DIR/vtk/coupled.pvd. SI units: m, Pa, N/m; the contact "
            "angle is given in degrees."
        ),
    )
    add_displacement_options(p)
    mode = p.add_mutually_exclusive_group()
    mode.add_argument(
        "--pc-steps",
        type=integer,
        default=100,
        metavar="K",
        help="K uniform Pc steps up to the last invasion of the uncoupled drainage (default 100)",
    )
    mode.add_argument("--events", action="store_true", help="one Haines jump a step")
    p.add_argument(
        "--stiffness",
        type=number,
        default=1e8,
        metavar="E",
        help="contact modulus of the DEM in Pa (default 1e8, the generator's)",
    )
    p.add_argument(
        "--friction", type=number, help="interparticle friction (default: the packing's, or 0.5)"
    )
    p.add_argument(
        "--confining-stress",
        type=number,
        metavar="PA",
        help="servo-control the high walls to this net stress over Pn in Pa (default: fixed)",
    )
    p.add_argument("--threads", type=integer, default=0, help="worker threads (0: all cores)")
    p.add_argument("--no-vtk", action="store_true", help="do not write the ParaView series")
    p.add_argument("-o", "--output", required=True, metavar="DIR", help="output directory")
    p.set_defaults(run=run)


def run(args) -> int:
    from pathlib import Path

    from tetrapore import coupled_drainage, read_packing
    from tetrapore._files import atomic_path, writable_folder
    from tetrapore.budget import check_spheres

    outdir = Path(args.output)
    writable_folder(outdir, "output folder", missing_ok=True)
    packing = read_packing(args.packing)
    check_spheres(packing.n)
    t0 = time.perf_counter()
    result = coupled_drainage(
        packing,
        "events" if args.events else args.pc_steps,
        stiffness=args.stiffness,
        friction=args.friction,
        confining_stress=args.confining_stress,
        sigma=args.sigma,
        theta=math.radians(args.theta_deg),
        sides=args.sides,
        window=args.window,
        axis=args.axis,
        inlet=args.inlet,
        threads=args.threads,
    )
    elapsed = time.perf_counter() - t0
    outdir.mkdir(parents=True, exist_ok=True)
    written = [outdir / "coupled.csv", outdir / "summary.json"]
    with atomic_path(written[0]) as tmp:
        result.to_csv(tmp)
    summary = result.summary_dict()
    summary["elapsed_s"] = elapsed
    with atomic_path(written[1]) as tmp:
        tmp.write_text(json.dumps(summary, indent=2) + "\n")
    if not args.no_vtk:
        written.append(result.to_vtk(outdir / "vtk"))
    print(result.summary())
    print("wrote:")
    for path in written:
        print(f"  {path}")
    return 130 if result.interrupted else 0
