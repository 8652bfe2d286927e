"""The ``cpgwalk`` command line: one module per command, the shared flags and helpers in ``_common``.

Argument errors exit with argparse's status 2; every :class:`~cpgwalk.CpgwalkError` (and a file-system or
connection error) ends the command with one line ``cpgwalk <command>: error: <message>`` and status 2, the
status of argparse's own argument errors.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from ..exceptions import CpgwalkError
from . import _common, bench, experiment, gait, optimize, sim2sim, walk
from ._common import CliError

__all__ = ["CliError", "build_parser", "main"]

#: The command modules, in the order ``cpgwalk --help`` lists them.
COMMANDS = (walk, optimize, experiment, gait, sim2sim, bench)


def build_parser() -> argparse.ArgumentParser:
    """The ``cpgwalk`` parser with every command's subparser."""
    from .. import __version__

    parser = argparse.ArgumentParser(
        prog="cpgwalk",
        description="Biped walking with an evolutionary optimized Matsuoka CPG (Park et al.), simulated in rapier3d.",
        epilog=_common.OUT_RULE,
    )
    parser.add_argument("--version", action="version", version=f"cpgwalk {__version__}")
    # Required: `cpgwalk` alone prints the usage and exits 2, argparse's status for a missing argument.
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for command in COMMANDS:
        command.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (argument errors raise SystemExit with status 2)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    from ..provenance import set_command

    set_command(sys.argv[1:] if argv is None else list(argv))
    try:
        return int(args.handler(args) or 0)
    except (CpgwalkError, OSError) as exc:
        print(f"cpgwalk {args.command}: error: {_common.message(exc)}", file=sys.stderr)
        return 2
