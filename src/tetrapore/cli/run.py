"""`tetrapore run CASE.toml`: run (or finish) the ensemble of a case file."""

from __future__ import annotations

from tetrapore.cli import integer


def add_parser(sub) -> None:
    p = sub.add_parser(
        "run",
        help="run the ensemble of a TOML case file (resumable)",
        description="Pack, network and drain every run of CASE.toml (and take it through the "
        "capillary cycle of its [[steps]], if any), saving each finished run at once; rerunning "
        "the same command skips the finished runs and recomputes damaged ones.",
    )
    p.add_argument("case", help="TOML case file (see examples/culligan2004.toml)")
    add_ensemble_options(p)
    p.set_defaults(run=run)


def add_ensemble_options(p) -> None:
    p.add_argument("-o", "--out", help="output folder (default results/<case name>)")
    p.add_argument("--runs", type=integer, help="number of runs (default: the case's)")
    p.add_argument("--workers", type=integer, help="local worker processes (default: all cores)")
    p.add_argument("--scheduler", help="Dask scheduler address, e.g. tcp://host:8786")
    p.add_argument(
        "--experiment",
        metavar="CSV",
        help="experimental curve (columns sw, p_star) to overlay on the figure",
    )
    p.add_argument("--no-figures", action="store_true", help="skip the figures")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def run_case(case, args) -> int:
    from pathlib import Path

    from tetrapore.ensembles.runner import ensemble
    from tetrapore.results.figures import read_experiment_csv

    if args.experiment is not None and not args.no_figures:
        read_experiment_csv(args.experiment)  # a bad file fails now, not after the runs
    out = Path(args.out or Path("results") / case.name)
    result = ensemble(
        case,
        runs=args.runs,
        workers=args.workers,
        scheduler=args.scheduler,
        out=out,
        progress=not args.quiet,
    )
    print(result.summary())
    if not args.no_figures:
        from tetrapore.ensembles.report import write_figures

        for path in write_figures(result, experiment_csv=args.experiment):
            print(f"  wrote {path}")
    return 0


def run(args) -> int:
    from tetrapore.case import Case

    return run_case(Case.from_toml(args.case), args)
