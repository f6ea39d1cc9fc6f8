"""`tetrapore network PACKING`: build the pore network, print its summary, save its arrays."""

from __future__ import annotations

from pathlib import Path

from tetrapore.cli import integer, number


def add_parser(sub) -> None:
    p = sub.add_parser(
        "network",
        help="build the pore network of a packing file and print its summary",
        description="Build the regular-triangulation pore network of PACKING (a text file, "
        "metres) and print counts, porosities and entry-pressure percentiles (Pa and P*).",
    )
    p.add_argument("packing", help="packing file: '# box ...' line, then 'x y z r' lines (m)")
    p.add_argument("--sigma", type=number, default=0.0728, help="interfacial tension, N/m")
    p.add_argument(
        "--theta-deg",
        type=number,
        default=0.0,
        help="contact angle through the wetting phase, degrees in [0, 90) (default 0)",
    )
    p.add_argument("--threads", type=integer, default=0, help="worker threads (0: all cores)")
    p.add_argument("--out", metavar="FILE.npz", help="write every network array to FILE.npz")
    p.add_argument(
        "--compress",
        action="store_true",
        help="deflate FILE.npz: about half the size, many times slower to write and read",
    )
    p.set_defaults(run=run)


def run(args) -> int:
    import tetrapore as tp
    from tetrapore._files import writable_folder
    from tetrapore.budget import check_spheres

    if args.compress and not args.out:
        raise ValueError("--compress deflates the file of --out: give --out FILE.npz too")
    if args.out:
        out = Path(args.out)
        if out.is_dir():
            raise IsADirectoryError(f"--out {out} is a folder: give a file name, e.g. net.npz")
        writable_folder(out.parent, "folder of --out")
    packing = tp.read_packing(args.packing)
    check_spheres(packing.n)
    net = tp.PoreNetwork.from_packing(
        packing, theta=args.theta_deg, degrees=True, threads=args.threads
    )
    print(net.summary(sigma=args.sigma))
    t = net.timings
    print(
        f"  time: triangulation {t['triangulation_s']:.3f} s, pores {t['pores_s']:.3f} s, "
        f"throats {t['throats_s']:.3f} s"
    )
    if args.out:
        print(f"arrays written to {net.save(args.out, compress=args.compress)}")
    return 0
