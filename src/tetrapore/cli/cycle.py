"""`tetrapore cycle`: primary drainage, imbibition and the loops of a packing's network."""

from __future__ import annotations

import json
import math
import time

from tetrapore.cli import number
from tetrapore.cli.drain import add_displacement_options, load_network


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "cycle",
        help="capillary cycle: drainage and imbibition between reversal pressures",
        description=(
            "Build the pore network of PACKING and run the capillary cycle from full wetting "
            "saturation: primary drainage up to the first reversal, imbibition down to the "
            "second, drainage up to the third... (main imbibition: a reversal at 0). SI units: "
            "m, Pa, N/m; the contact angle is given in degrees."
        ),
    )
    add_displacement_options(p)
    p.add_argument(
        "--reversals",
        nargs="+",
        type=number,
        required=True,
        metavar="PC",
        help="reversal capillary pressures in Pa (or P* with --p-star), alternately up and down",
    )
    p.add_argument(
        "--p-star",
        action="store_true",
        help="--reversals are dimensionless P* = Pc Dbar / sigma (Dbar: the mean diameter)",
    )
    p.add_argument(
        "--criterion",
        choices=("rings", "inscribed", "yade"),
        default="rings",
        help="pore-filling threshold of imbibition (default rings: meeting pendular rings)",
    )
    p.add_argument(
        "--no-films",
        action="store_true",
        help="the wetting phase reaches a pore only through the pores it fills (default: films)",
    )
    p.add_argument(
        "--snap-off",
        choices=("rings", "section", "off"),
        default=None,
        help="snap-off model of imbibition (default rings with films, off without)",
    )
    p.add_argument(
        "--steps",
        type=int,
        default=None,
        metavar="N",
        help="stepped mode: N uniform pressure steps per branch (default: every event)",
    )
    p.add_argument("-o", "--output", required=True, metavar="DIR", help="output directory")
    p.add_argument(
        "--vtk",
        action="store_true",
        help="also write DIR/branch_K.vtm, the state at the end of every branch, for ParaView",
    )
    p.set_defaults(run=run)


def run(args) -> int:
    from tetrapore import cycle
    from tetrapore._files import atomic_path
    from tetrapore.displacement.phases import PHASE_NAMES

    outdir, network, timings = load_network(args)
    scale = args.sigma / network.mean_diameter if args.p_star else 1.0
    snap = {None: None, "off": False}.get(args.snap_off, args.snap_off)
    t0 = time.perf_counter()
    result = cycle(
        network,
        [v * scale for v in args.reversals],
        sigma=args.sigma,
        theta=math.radians(args.theta_deg),
        criterion=args.criterion,
        films=not args.no_films,
        snap_off=snap,
        sides=args.sides,
        window=args.window,
        axis=args.axis,
        inlet=args.inlet,
        steps=args.steps,
    )
    timings["cycle_s"] = time.perf_counter() - t0
    written = [outdir / "cycle.csv", outdir / "summary.json"]
    outdir.mkdir(parents=True, exist_ok=True)
    with atomic_path(written[0]) as tmp:
        result.to_csv(tmp)
    summary = {
        "reversals_pa": list(result.reversals),
        "residual_sw": result.residual_sw,
        "residual_nw": result.residual_nw,
        "branches": [
            {
                "direction": b.direction,
                "pc_start_pa": b.pc_start,
                "pc_end_pa": b.pc_end,
                "sw_start": float(b.sw[0]),
                "sw_end": float(b.sw[-1]),
                "points": int(b.pc.shape[0]),
            }
            for b in result.branches
        ],
        "criterion": args.criterion,
        "films": not args.no_films,
        "steps_per_branch": args.steps,
        "snap_off": next(
            (b.result.snap_off for b in result.branches if b.direction == "imbibition"), None
        ),
        "sigma_n_per_m": args.sigma,
        "theta_rad": math.radians(args.theta_deg),
        "mean_diameter_m": network.mean_diameter,
        "phase_codes": {str(k): v for k, v in PHASE_NAMES.items()},
        "timings": timings,
    }
    with atomic_path(written[1]) as tmp:
        tmp.write_text(json.dumps(summary, indent=2) + "\n")
    if args.vtk:
        for k, b in enumerate(result.branches):
            written += list(b.to_vtk(outdir / f"branch_{k}", network).values())
    print(result.summary())
    print("wrote:")
    for path in written:
        print(f"  {path}")
    return 0
