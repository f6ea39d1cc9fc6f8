"""`tetrapore drain`: primary drainage of a packing's pore network."""

from __future__ import annotations

import csv
import json
import math
import time
from pathlib import Path

import numpy as np

from tetrapore.cli import integer, number


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "drain",
        help="primary drainage with trapping (Pc-Sw curve)",
        description=(
            "Build the pore network of PACKING and drain it from the inlet wall "
            "(non-wetting reservoir; the top, z high, by default) to the opposite wall "
            "(wetting reservoir). SI units: m, Pa, N/m; the contact angle is given in degrees."
        ),
    )
    add_displacement_options(p)
    mode = p.add_mutually_exclusive_group()
    mode.add_argument(
        "--steps", type=integer, metavar="N", help="N uniform Pc steps up to the last invasion"
    )
    mode.add_argument(
        "--continuous", action="store_true", help="record every Haines jump (the default)"
    )
    p.add_argument("-o", "--output", required=True, metavar="DIR", help="output directory")
    p.add_argument(
        "--vtk",
        action="store_true",
        help="also write DIR/drainage.vtm (spheres and pores with their phase) for ParaView",
    )
    p.set_defaults(run=run)


def add_displacement_options(p) -> None:
    """PACKING and the options every displacement command shares (boundary, window, fluids)."""
    p.add_argument("packing", metavar="PACKING", help="packing file (x y z r, with '# box')")
    p.add_argument(
        "--sides",
        choices=("open", "closed"),
        default="open",
        help="side walls open (default) or closed",
    )
    p.add_argument(
        "--axis", choices=("x", "y", "z"), default="z", help="axis of the flow (default z)"
    )
    p.add_argument(
        "--inlet",
        choices=("high", "low"),
        default="high",
        help="wall of --axis where the non-wetting phase enters (default high: the top)",
    )
    p.add_argument(
        "--window",
        nargs=6,
        type=number,
        metavar=("X0", "Y0", "Z0", "X1", "Y1", "Z1"),
        help="measurement window in m (pores counted by their centroid)",
    )
    p.add_argument(
        "--sigma",
        type=number,
        default=0.0728,
        help="interfacial tension in N/m (default 0.0728, water-air)",
    )
    p.add_argument(
        "--theta-deg",
        type=number,
        default=0.0,
        help="contact angle through the wetting phase, degrees in [0, 90) (default 0)",
    )


def _build_network(packing):
    # Imported here: the network stage is heavy and optional for other commands.
    from tetrapore import PoreNetwork

    return PoreNetwork.from_packing(packing)


def load_network(args) -> tuple:
    """The output folder (checked before any work), the network of PACKING and the timings."""
    from tetrapore import read_packing
    from tetrapore._files import writable_folder
    from tetrapore.budget import check_spheres

    outdir = Path(args.output)
    writable_folder(outdir, "output folder", missing_ok=True)
    t0 = time.perf_counter()
    packing = read_packing(args.packing)
    check_spheres(packing.n)
    t1 = time.perf_counter()
    network = _build_network(packing)
    t2 = time.perf_counter()
    return outdir, network, {"read_s": t1 - t0, "network_s": t2 - t1}


def run(args) -> int:
    from tetrapore import drainage

    outdir, network, timings = load_network(args)
    t2 = time.perf_counter()
    result = drainage(
        network,
        sigma=args.sigma,
        theta=math.radians(args.theta_deg),
        sides=args.sides,
        window=args.window,
        steps=args.steps,
        axis=args.axis,
        inlet=args.inlet,
    )
    timings["drainage_s"] = time.perf_counter() - t2
    written = write_outputs(result, outdir, timings)
    if args.vtk:
        written += list(result.to_vtk(outdir / "drainage", network).values())
    print(result.summary())
    print("wrote:")
    for path in written:
        print(f"  {path}")
    return 0


def write_outputs(result, outdir: Path, timings: dict) -> list[Path]:
    """Write a DrainageResult into `outdir`; returns the paths written.

    ``curve.csv`` (pc_pa, p_star, sw), ``summary.json`` (headline numbers,
    parameters, phase codes), ``pores.npz`` (per-pore arrays of
    `DrainageResult.pore_table` and the phase codes), ``clusters.csv`` (one
    row a trapped cluster) and ``result.npz`` (everything, for
    `DrainageResult.load`). Each file is written whole or not at all.
    """
    from tetrapore._files import atomic_path
    from tetrapore.displacement.result import STATE_NAMES

    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    paths = {name: outdir / name for name in ("curve.csv", "summary.json", "pores.npz")}
    paths["clusters.csv"] = outdir / "clusters.csv"
    with atomic_path(paths["curve.csv"]) as tmp:
        result.to_csv(tmp)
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
        "axis": "xyz"[result.axis],
        "inlet": result.inlet,
        "window_m": list(result.window) if result.window is not None else None,
        "sigma_n_per_m": result.sigma,
        "theta_rad": result.theta,
        "mean_diameter_m": result.mean_diameter,
        "phase_codes": {str(k): v for k, v in STATE_NAMES.items()},
        "never_drained_invasion_pc": "inf",
        "timings": {**timings, **result.timings},
    }
    with atomic_path(paths["summary.json"]) as tmp:
        tmp.write_text(json.dumps(summary, indent=2) + "\n")
    codes = np.array(list(STATE_NAMES.values()))  # name of code k at index k
    with atomic_path(paths["pores.npz"]) as tmp, open(tmp, "wb") as f:
        np.savez(f, phase_codes=codes, **result.pore_table())
    tr = result.trapped
    with atomic_path(paths["clusters.csv"]) as tmp, open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["cluster", "pc_trap_pa", "volume_m3", "counted_volume_m3", "n_pores"])
        for i in range(len(tr)):
            w.writerow(
                [
                    i,
                    repr(float(tr.pc_trap[i])),
                    repr(float(tr.volume[i])),
                    repr(float(tr.counted_volume[i])),
                    int(tr.n_pores[i]),
                ]
            )
    paths["result.npz"] = result.save(outdir / "result.npz")
    return list(paths.values())
