"""The `tetrapore` command line: one module a subcommand, each with
``add_parser(subparsers)`` and ``run(args) -> int``."""

from __future__ import annotations

import argparse
import importlib
import sys

from tetrapore import __version__

#: Subcommand modules of tetrapore.cli, in the order --help lists them.
COMMANDS = ("demo", "run", "pack", "network", "drain")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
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
    except (ValueError, OSError) as exc:
        # Input problems end with their message, not a traceback.
        print(f"tetrapore {args.command}: error: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
