"""`tetrapore pack`: a dense random packing by DEM (REFD), written in the SPEC 2 format."""

from __future__ import annotations

import sys
from pathlib import Path

from tetrapore.cli import integer, number


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "pack",
        help="generate a dense random sphere packing (DEM, REFD)",
        description=(
            "Grow a dense random packing of a grain-size distribution to a target box "
            "porosity by DEM with radius expansion and friction decrease. Lengths in metres."
        ),
    )
    p.add_argument("--psd", default="culligan2004", help="built-in distribution (culligan2004)")
    p.add_argument("--porosity", type=number, required=True, help="target porosity of the box")
    size = p.add_mutually_exclusive_group(required=True)
    size.add_argument("--n", type=integer, help="number of spheres (the cubic box side follows)")
    size.add_argument(
        "--box",
        type=number,
        nargs="+",
        metavar="L",
        help="cube side L, or X0 Y0 Z0 X1 Y1 Z1 (m); the number of spheres follows",
    )
    p.add_argument("--seed", type=integer, default=0, help="random seed (default 0)")
    p.add_argument("--friction", type=number, default=None, help="friction restored at the end")
    p.add_argument("--threads", type=integer, default=0, help="worker threads (0: all cores)")
    p.add_argument(
        "--periodic", default="", metavar="AXES",
        help="axes along which the box is periodic, e.g. xy or xyz (default: walls everywhere)",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("-o", "--output", required=True, help="output file (text, SPEC 2 format)")
    p.set_defaults(run=run)


def run(args) -> int:
    from tetrapore._files import writable_folder
    from tetrapore.budget import check_packing
    from tetrapore.packing.generate import generate_packing

    box = None
    if args.box is not None:
        if len(args.box) not in (1, 6):
            raise ValueError("--box takes a side L or six numbers X0 Y0 Z0 X1 Y1 Z1 (m)")
        box = args.box[0] if len(args.box) == 1 else args.box
        if len(args.box) == 1 and box <= 0:
            raise ValueError(f"--box: the cube side must be > 0 (m), got {box}")
    out = Path(args.output)
    if out.is_dir():
        raise IsADirectoryError(f"output {out} is a folder: give a file name, e.g. {out}/pack.txt")
    writable_folder(out.parent, "folder of the output file")
    check_packing(args.psd, args.porosity, n=args.n, box=box)
    packing = generate_packing(
        args.psd,
        args.porosity,
        n=args.n,
        box=box,
        seed=args.seed,
        friction=args.friction,
        threads=args.threads,
        progress=not args.quiet,
        periodic=args.periodic or False,
    )
    path = packing.save(out)
    rep = packing.metadata["dem"]
    print(
        f"{path}: {packing.n} spheres, box porosity {rep['porosity_box']:.4f}, inner window "
        f"{rep['porosity_window']:.4f}, unbalanced force ratio "
        f"{rep['unbalanced_force_ratio']:.1e}, {rep['steps']} steps",
        file=sys.stderr,
    )
    return 0
