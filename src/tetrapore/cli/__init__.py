"""The `tetrapore` command line: one module a subcommand, each with
``add_parser(subparsers)`` and ``run(args) -> int``.

Every error ends the command with one line on stderr naming the cause and a
nonzero exit code (2 for a command line that does not parse: an unknown
option, a word where a number goes; 1 for a value out of its range or bad
input), without a traceback, and before any output file is changed.
"""

from __future__ import annotations

import argparse
import importlib
import math
import re
import sys

from tetrapore import __version__

#: Subcommand modules of tetrapore.cli, in the order --help lists them.
COMMANDS = ("demo", "run", "rev", "pack", "network", "drain", "cycle", "flow", "couple")

# argparse takes only -1 and -1.5 for negative numbers, not -1e-3: this also
# accepts the exponent form, so that "--window -1e-3 ..." reads as numbers.
_NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line (with a pointer to --help)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE_NUMBER

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="tetrapore",
        description="Pore-scale two-phase flow in sphere packings (SI units: m, Pa, N/m).",
    )
    parser.add_argument("--version", action="version", version=f"tetrapore {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        importlib.import_module(f"tetrapore.cli.{name}").add_parser(sub)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    try:
        check_ranges(args)
        return int(args.run(args) or 0)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except (ValueError, OSError, MemoryError) as exc:
        # Input problems end with their message, not a traceback.
        text = " ".join(str(exc).split()) or type(exc).__name__
        print(f"tetrapore {args.command}: error: {text}", file=sys.stderr)
        return 1


# -- argument types parse; the ranges are checked after parsing, before any work.


def number(text: str) -> float:
    """A finite float."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
    return value


def integer(text: str) -> int:
    """An integer."""
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None


# Option destination -> (option, test, what the value must be). One meaning a name
# in every subcommand.
_RANGES = {
    "sigma": ("--sigma", lambda v: v > 0, "must be > 0 (N/m)"),
    "theta_deg": (
        "--theta-deg",
        lambda v: 0 <= v < 90,
        "is the contact angle in degrees through the wetting phase and must be in [0, 90) "
        "for a drainage",
    ),
    "porosity": ("--porosity", lambda v: 0 < v < 1, "must be between 0 and 1 (exclusive)"),
    "friction": ("--friction", lambda v: v >= 0, "must be >= 0"),
    "n": ("--n", lambda v: v >= 1, "must be an integer >= 1"),
    "seed": ("--seed", lambda v: v >= 0, "must be an integer >= 0"),
    "threads": ("--threads", lambda v: v >= 0, "must be an integer >= 0 (0: all cores)"),
    "workers": ("--workers", lambda v: v >= 1, "must be an integer >= 1"),
    "runs": ("--runs", lambda v: v >= 1, "must be an integer >= 1"),
    "steps": ("--steps", lambda v: v >= 1, "must be an integer >= 1"),
    "points": ("--points", lambda v: v >= 2, "must be an integer >= 2"),
    "mu": ("--mu", lambda v: v > 0, "must be > 0 (Pa s)"),
    "delta_p": ("--delta-p", lambda v: v != 0, "must be nonzero (Pa)"),
    "pc_steps": ("--pc-steps", lambda v: v >= 1, "must be an integer >= 1"),
    "stiffness": ("--stiffness", lambda v: v > 0, "must be > 0 (Pa)"),
    "confining_stress": ("--confining-stress", lambda v: v > 0, "must be > 0 (Pa)"),
}


def check_ranges(args) -> None:
    """Raise ValueError naming the first option whose value is out of its range."""
    for dest, (option, ok, must) in _RANGES.items():
        value = getattr(args, dest, None)
        if value is not None and not ok(value):
            raise ValueError(f"{option} {must}, got {value:g}")


if __name__ == "__main__":
    sys.exit(main())
