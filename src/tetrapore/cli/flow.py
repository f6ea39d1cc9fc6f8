"""`tetrapore flow PACKING`: permeability of a packing's network, and with --relperm the
relative permeabilities along a primary drainage."""

from __future__ import annotations

from tetrapore.cli import integer, number


def add_parser(sub) -> None:
    from tetrapore.flow import LENGTHS, SOLVERS, WALL_CONDITIONS

    p = sub.add_parser(
        "flow",
        help="permeability of a packing file's pore network (single-phase Stokes flow)",
        description="Build the pore network of PACKING (a text file, metres), impose a pressure "
        "drop between the two walls across AXIS (no flow through the others) and print the "
        "permeability (m^2 and darcy), the flow rate and the Darcy velocity.",
    )
    p.add_argument("packing", help="packing file: '# box ...' line, then 'x y z r' lines (m)")
    p.add_argument(
        "--axis",
        choices=["x", "y", "z", "all"],
        default="z",
        help="flow axis, inlet its low wall (default z; 'all' for every walled axis)",
    )
    p.add_argument("--mu", type=number, default=1e-3, help="dynamic viscosity, Pa s (1e-3)")
    p.add_argument("--delta-p", type=number, default=1.0, help="pressure drop, Pa (default 1)")
    p.add_argument("--length", choices=LENGTHS, default="dual", help="throat length rule")
    p.add_argument("--walls", choices=WALL_CONDITIONS, default="no-slip", help="wall condition")
    p.add_argument("--solver", choices=SOLVERS, default="amg", help="linear solver")
    p.add_argument("--threads", type=integer, default=0, help="worker threads (0: all cores)")
    p.add_argument(
        "--vtk", metavar="STEM", help="write ParaView files STEM_pores.vtu ... with the pressures"
    )
    p.add_argument(
        "--relperm",
        metavar="FILE.csv",
        help="also drain the network along AXIS (non-wetting phase from its high wall, open "
        "sides, theta 0) and write kr_w and kr_nw against Sw to FILE.csv",
    )
    p.add_argument("--sigma", type=number, default=0.0728, help="for --relperm: N/m (0.0728)")
    p.add_argument(
        "--points", type=integer, default=40, help="for --relperm: points of the curve (40)"
    )
    p.set_defaults(run=run)


def run(args) -> int:
    from pathlib import Path

    import tetrapore as tp
    from tetrapore._files import writable_folder
    from tetrapore.budget import check_spheres

    if args.relperm:
        if args.axis == "all":
            raise ValueError("--relperm needs one flow axis: give --axis x, y or z")
        out = Path(args.relperm)
        if out.is_dir():
            raise IsADirectoryError(f"--relperm {out} is a folder: give a file name, e.g. kr.csv")
        writable_folder(out.parent, "folder of --relperm")
    packing = tp.read_packing(args.packing)
    check_spheres(packing.n)
    net = tp.PoreNetwork.from_packing(packing, threads=args.threads)
    cond = tp.throat_conductances(
        net, args.mu, length=args.length, walls=args.walls, threads=args.threads
    )
    # "all": the axes with walls (a periodic axis has no inlet and outlet).
    walled = [a for a, wraps in zip("xyz", packing.periodic, strict=True) if not wraps]
    axes = walled if args.axis == "all" else (args.axis,)
    for axis in axes:
        res = tp.permeability(
            net, axis, delta_p=args.delta_p, solver=args.solver, conductances=cond
        )
        print(res.summary())
        if args.vtk:
            stem = args.vtk if len(axes) == 1 else f"{args.vtk}_{axis}"
            paths = res.write_vtk(stem)
            print(f"  ParaView files: {paths['multiblock']}")
    if args.relperm:
        drained = tp.drainage(net, args.sigma, axis=args.axis)
        kr = tp.relative_permeability(
            net,
            drained,
            mu_w=args.mu,
            max_points=args.points,
            conductances=cond,
            solver="auto" if args.solver == "amg" else args.solver,
            threads=args.threads,
        )
        kr.to_csv(args.relperm)
        print(kr.summary())
        print(f"  curve written to {args.relperm}")
    return 0
