"""`tetrapore rev CASE.toml`: the size study (representative elementary volume)."""

from __future__ import annotations

from tetrapore.cli import integer, number


def add_parser(sub) -> None:
    p = sub.add_parser(
        "rev",
        help="size study: capillary curves and their spread against the box size (resumable)",
        description=(
            "Run the ensemble of CASE.toml at several cubic box sizes (in mean diameters), with "
            "open and with closed side walls, and gather breakthrough P*, residual Sw and the "
            "mean curves with their spread against size. Each size is a resumable ensemble in "
            "its own folder."
        ),
    )
    p.add_argument("case", help="TOML case file (its box, n, sides and window are replaced)")
    p.add_argument(
        "--sizes",
        nargs="+",
        type=number,
        default=[5.0, 10.0, 15.0, 20.0, 30.0],
        metavar="L",
        help="box sides in mean diameters (default 5 10 15 20 30)",
    )
    p.add_argument(
        "--sides",
        nargs="+",
        choices=("open", "closed", "periodic"),
        default=["open", "closed"],
        help="side walls to study: open, closed, or none (periodic along x and y); "
        "default open and closed",
    )
    p.add_argument(
        "--margin",
        type=number,
        default=1.0,
        help="mean diameters left out along every wall when Sw is counted (default 1)",
    )
    p.add_argument("--runs", type=integer, help="packings per size (default: the case's)")
    p.add_argument("-o", "--out", help="output folder (default results/<case name>_rev)")
    p.add_argument("--workers", type=integer, help="local worker processes (default: all cores)")
    p.add_argument("--scheduler", help="Dask scheduler address, e.g. tcp://host:8786")
    p.add_argument("--no-figures", action="store_true", help="skip the figure")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(run=run)


def run(args) -> int:
    from pathlib import Path

    from tetrapore.case import Case
    from tetrapore.ensembles.size_study import size_study

    case = Case.from_toml(args.case)
    out = Path(args.out or Path("results") / f"{case.name}_rev")
    result = size_study(
        case,
        args.sizes,
        args.sides,
        runs=args.runs,
        margin=args.margin,
        workers=args.workers,
        scheduler=args.scheduler,
        out=out,
        progress=not args.quiet,
    )
    print(result.summary())
    print(f"  wrote {out / 'size_study.csv'}")
    if not args.no_figures:
        from tetrapore.results.figures import _new_figure, save_figure

        fig, axes = _new_figure(13.5, 4.2, ncols=3)
        result.plot(axes)
        for path in save_figure(fig, out / "size_study"):
            print(f"  wrote {path}")
    return 0
