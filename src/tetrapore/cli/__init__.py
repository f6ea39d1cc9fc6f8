"""The `tetrapore` command line: one module a subcommand, each with
``add_parser(subparsers)`` and ``run(args) -> int``.

Every error ends the command with one line on stderr naming the cause and a
nonzero exit code (2 for a bad command line, 1 for bad input found later),
without a traceback, and before any output file is changed.
"""

from __future__ import annotations

import argparse
import importlib
import math
import re
import sys

from tetrapore import __version__

#: Subcommand modules of tetrapore.cli, in the order --help lists them.
COMMANDS = ("demo", "run", "pack", "network", "drain")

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
        return int(args.run(args) or 0)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except (ValueError, OSError, MemoryError) as exc:
        # Input problems end with their message, not a traceback.
        text = " ".join(str(exc).split()) or type(exc).__name__
        print(f"tetrapore {args.command}: error: {text}", file=sys.stderr)
        return 1


# -- argument types: each refuses a bad value with the valid range -----------


def _number(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
    return value


def _integer(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None


def number(text: str) -> float:
    """A finite float."""
    return _number(text)


def positive(text: str) -> float:
    """A finite float > 0."""
    value = _number(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {text}")
    return value


def fraction(text: str) -> float:
    """A float strictly between 0 and 1."""
    value = _number(text)
    if not 0 < value < 1:
        raise argparse.ArgumentTypeError(f"must be between 0 and 1 (exclusive), got {text}")
    return value


def at_least(low: int):
    """An integer >= `low`."""

    def check(text: str) -> int:
        value = _integer(text)
        if value < low:
            raise argparse.ArgumentTypeError(f"must be an integer >= {low}, got {text}")
        return value

    check.__name__ = f"integer >= {low}"
    return check


def contact_angle_deg(text: str) -> float:
    """A contact angle in degrees, in [0, 90)."""
    value = _number(text)
    if not 0 <= value < 90:
        raise argparse.ArgumentTypeError(
            f"the contact angle is in degrees through the wetting phase and must be in "
            f"[0, 90) for a drainage, got {text}"
        )
    return value


if __name__ == "__main__":
    sys.exit(main())
