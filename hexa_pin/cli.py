"""The `hexa-pin` command: `main(argv=None) -> int`, one module per subcommand.

Exit status: 0 success, 1 a check failed (e.g. `verify` beyond tolerance), 2 bad input
(one line on stderr naming the value and what is allowed; no traceback), 130 interrupted,
141 standard output closed early (e.g. `hexa-pin indices --json | head`), as a shell
reports a pipeline's writer ended by SIGPIPE.
"""

from __future__ import annotations

import argparse
import importlib
import io
import os
import sys
from collections.abc import Callable, Sequence
from typing import NoReturn

from hexa_pin import __version__
from hexa_pin.errors import HexaPinError

#: Subcommand modules under `hexa_pin.commands`, in the order `--help` lists them. Each
#: exposes `register(subparsers)`, which adds its parser and sets `func(args) -> int`.
COMMANDS: tuple[str, ...] = (
    "reproduce",
    "verify",
    "indices",
    "cycle",
    "optimize",
    "plot",
    "export_urdf",
    "view",
    "explore",
)


#: Exit status for a reader that closed standard output early: 128 + SIGPIPE, as shells say.
EXIT_PIPE_CLOSED = 141


class _Parser(argparse.ArgumentParser):
    """Usage errors as one line (the value and what is allowed), exit status 2."""

    def error(self, message: str) -> NoReturn:
        if message.startswith("argument -") and message.endswith(": expected one argument"):
            # argparse takes a value such as "-0.02,0,0.3" for an option: it must be attached
            option = message.split(":")[0].split("/")[-1].removeprefix("argument ")
            message += f" (to give one starting with '-', attach it: {option}=VALUE)"
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="hexa-pin",
        description="Verify, optimise and export designs of the 6-DOF Hexa parallel robot.",
        epilog="exit status: 0 done, 1 a check failed, 2 bad input (one line on stderr), "
        f"130 interrupted, {EXIT_PIPE_CLOSED} standard output closed early",
    )
    parser.add_argument("--version", action="version", version=f"hexa-pin {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in COMMANDS:
        importlib.import_module(f"hexa_pin.commands.{name}").register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    return pipe_safe(lambda: _run(argv))


def pipe_safe(run: Callable[[], int]) -> int:
    """`run()`'s exit status, or EXIT_PIPE_CLOSED without a traceback if stdout's reader left.

    The tools' scripts end through it too, so `python tools/... --json | head` behaves alike.
    """
    try:
        status = run()
        sys.stdout.flush()  # here, not at exit, where a closed pipe would print a traceback
        return status
    except BrokenPipeError:
        _discard_stdout()
        return EXIT_PIPE_CLOSED


def _discard_stdout() -> None:
    """Point stdout at /dev/null, so that the interpreter's flush at exit cannot fail again."""
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, io.UnsupportedOperation):  # replaced by a capturing object
        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, fd)
    os.close(devnull)


def _run(argv: Sequence[str] | None) -> int:
    parser = build_parser()
    words = list(sys.argv[1:] if argv is None else argv)
    if words and words[0].startswith("-") and words[0] not in ("-h", "--help", "--version"):
        # argparse would only say that COMMAND is missing
        print(f"hexa-pin: error: unrecognized option {words[0]}: give a COMMAND first "
              "(see hexa-pin --help)", file=sys.stderr)
        return 2
    try:
        args, extra = parser.parse_known_args(argv)
    except SystemExit as exc:  # argparse: --help (0) or a usage error (2)
        return int(exc.code or 0)
    if extra:  # argparse would blame the top-level parser: name the subcommand's
        print(f"hexa-pin {args.command}: error: unrecognized arguments: {' '.join(extra)} "
              f"(see hexa-pin {args.command} --help)", file=sys.stderr)
        return 2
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
