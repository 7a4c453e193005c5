"""The `hexa-pin` command: `main(argv=None) -> int`, one module per subcommand.

Exit status: 0 success, 1 a check failed (e.g. `verify` beyond tolerance), 2 bad input
(one line on stderr naming the value and what is allowed; no traceback).
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence
from typing import NoReturn

from hexa_pin import __version__
from hexa_pin.errors import HexaPinError

#: Subcommand modules under `hexa_pin.commands`, in the order `--help` lists them. Each
#: exposes `register(subparsers)`, which adds its parser and sets `func(args) -> int`.
COMMANDS: tuple[str, ...] = (
    "reproduce",
    "verify",
    "indices",
    "optimize",
    "plot",
    "export_urdf",
    "view",
)


class _Parser(argparse.ArgumentParser):
    """Usage errors as one line (the value and what is allowed), exit status 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="hexa-pin",
        description="Verify, optimise and export designs of the 6-DOF Hexa parallel robot.",
    )
    parser.add_argument("--version", action="version", version=f"hexa-pin {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"hexa_pin.commands.{name}")
        except ModuleNotFoundError as exc:
            if exc.name != f"hexa_pin.commands.{name}":
                raise
            continue  # a subcommand not written yet
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse: --help (0) or a usage error (2)
        return int(exc.code or 0)
    try:
        return int(args.func(args))
    except HexaPinError as exc:
        print(f"hexa-pin {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"hexa-pin {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
