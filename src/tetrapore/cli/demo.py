"""`tetrapore demo`: the seed paper's case (SPEC 6), end to end."""

from __future__ import annotations

from tetrapore.cli.run import add_ensemble_options, run_case


def add_parser(sub) -> None:
    p = sub.add_parser(
        "demo",
        help="the paper's case: 100 packings of Culligan et al.'s beads, figures in results/demo",
        description="Run the built-in case (src/tetrapore/cases/culligan2004.toml: 7 mm cube, "
        "box porosity 0.41, central 5 mm window, open sides, 100 packings, primary drainage to "
        "P* = 30 and main imbibition) and write the results, figures and a ParaView file to "
        "results/demo.",
    )
    add_ensemble_options(p)
    p.set_defaults(run=run, out="results/demo")


def run(args) -> int:
    from importlib.resources import files

    from tetrapore.case import Case

    case = Case.from_toml(files("tetrapore") / "cases" / "culligan2004.toml")
    return run_case(case, args)
