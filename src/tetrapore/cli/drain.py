"""`tetrapore drain`: primary drainage of a packing's pore network."""

from __future__ import annotations

import json
import math
import time
from pathlib import Path

import numpy as np


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "drain",
        help="primary drainage with trapping (Pc-Sw curve)",
        description=(
            "Build the pore network of PACKING and drain it from the top wall "
            "(non-wetting reservoir) to the bottom wall (wetting reservoir). "
            "SI units: m, Pa, N/m; the contact angle is given in degrees."
        ),
    )
    p.add_argument("packing", metavar="PACKING", help="packing file (x y z r, with '# box')")
    p.add_argument(
        "--sides",
        choices=("open", "closed"),
        default="open",
        help="side walls open (default) or closed",
    )
    p.add_argument(
        "--window",
        nargs=6,
        type=float,
        metavar=("X0", "Y0", "Z0", "X1", "Y1", "Z1"),
        help="measurement window in m (pores counted by their centroid)",
    )
    mode = p.add_mutually_exclusive_group()
    mode.add_argument(
        "--steps", type=int, metavar="N", help="N uniform Pc steps up to the last invasion"
    )
    mode.add_argument(
        "--continuous", action="store_true", help="record every Haines jump (the default)"
    )
    p.add_argument(
        "--sigma",
        type=float,
        default=0.0728,
        help="interfacial tension in N/m (default 0.0728, water-air)",
    )
    p.add_argument(
        "--theta-deg",
        type=float,
        default=0.0,
        help="contact angle through the wetting phase, degrees (default 0)",
    )
    p.add_argument("-o", "--output", required=True, metavar="DIR", help="output directory")
    p.add_argument(
        "--vtk",
        action="store_true",
        help="also write DIR/drainage.vtm (spheres and pores with their phase) for ParaView",
    )
    p.set_defaults(run=run)


def _build_network(packing):
    # Imported here: the network stage is heavy and optional for other commands.
    from tetrapore import PoreNetwork

    return PoreNetwork.from_packing(packing)


def run(args) -> int:
    from tetrapore import drainage, read_packing

    t0 = time.perf_counter()
    packing = read_packing(args.packing)
    t1 = time.perf_counter()
    network = _build_network(packing)
    t2 = time.perf_counter()
    result = drainage(
        network,
        sigma=args.sigma,
        theta=math.radians(args.theta_deg),
        sides=args.sides,
        window=args.window,
        steps=args.steps,
    )
    t3 = time.perf_counter()
    timings = {"read_s": t1 - t0, "network_s": t2 - t1, "drainage_s": t3 - t2}
    write_outputs(result, Path(args.output), timings)
    if args.vtk:
        result.to_vtk(Path(args.output) / "drainage", network)
    print(result.summary())
    return 0


def write_outputs(result, outdir: Path, timings: dict) -> None:
    """DIR/curve.csv, DIR/summary.json and DIR/pores.npz of a DrainageResult."""
    outdir.mkdir(parents=True, exist_ok=True)
    result.to_csv(outdir / "curve.csv")
    bt = result.breakthrough_pc
    summary = {
        # JSON has no infinity: a drainage that never breaks through gives null.
        "breakthrough_pa": bt if math.isfinite(bt) else None,
        "breakthrough_p_star": result.breakthrough_p_star if math.isfinite(bt) else None,
        "residual_sw": result.residual_sw,
        "n_trapped_clusters": len(result.trapped),
        "n_pores": result.n_pores,
        "n_throats": result.n_throats,
        "n_counted_pores": int(result.counted.sum()),
        "mode": result.mode,
        "sides": result.sides,
        "window_m": list(result.window) if result.window is not None else None,
        "sigma_n_per_m": result.sigma,
        "theta_rad": result.theta,
        "mean_diameter_m": result.mean_diameter,
        "timings": {**timings, **result.timings},
    }
    (outdir / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    tr = result.trapped
    np.savez(
        outdir / "pores.npz",
        invasion_pc=result.invasion_pc,
        state=result.state,
        counted=result.counted,
        pore_cluster=tr.pore_cluster,
        cluster_pc_trap=tr.pc_trap,
        cluster_volume=tr.volume,
    )
