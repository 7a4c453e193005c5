"""The `hexa-pin` command: `main(argv=None) -> int`, one module per subcommand.

Exit status: 0 success, 1 a check failed (e.g. `verify` beyond tolerance), 2 bad input
(one line on stderr naming the value and what is allowed; no traceback), 130 interrupted
(Ctrl-C), 143 terminated (SIGTERM, e.g. from `timeout`), 141 standard output closed early
(e.g. `hexa-pin indices --json | head`), as a shell reports a pipeline's writer ended by
SIGPIPE. SIGTERM is turned into an exception like Ctrl-C's, so that a command ends the same
way: outputs consistent, the last checkpoint written, worker processes ended.

Every OSError that reaches the command line, a full disk or a standard output that is full
(`> /dev/full`) or closed included, is one line naming the path and the reason, exit 2; the
writers leave nothing half-written (`hexa_pin.io.files`). Messages are kept to one line: a
line break inside a value (a path, say) is shown as `\\n`.
"""

from __future__ import annotations

import argparse
import contextlib
import errno
import importlib
import io
import os
import signal
import sys
import threading
from collections.abc import Callable, Iterator, Sequence
from types import FrameType
from typing import Any, NoReturn

from hexa_pin import __version__
from hexa_pin.errors import HexaPinError, Terminated, interruption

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
    "workspace",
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
        self.exit(2, one_line(f"{self.prog}: error: {message} (see {self.prog} --help)") + "\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="hexa-pin",
        description="Verify, optimise and export designs of closed-chain robots: the Hexa, the "
        "Delta, and yours.",
        epilog="exit status: 0 done, 1 a check failed, 2 bad input (one line on stderr), "
        f"130 interrupted, 143 terminated, {EXIT_PIPE_CLOSED} standard output closed early",
    )
    parser.add_argument("--version", action="version", version=f"hexa-pin {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in COMMANDS:
        importlib.import_module(f"hexa_pin.commands.{name}").register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    with _sigterm_raises(), _guarded_stdout() as guard:
        status = pipe_safe(lambda: _run(argv))
        if guard.error is not None and status == 0:  # swallowed on the way (argparse's help)
            print(one_line(f"hexa-pin: error: {os_error_text(guard.error)}"), file=sys.stderr)
            return 2
        return status


def one_line(text: str) -> str:
    """`text` with its line breaks shown as escapes, so that a message stays one line."""
    return text.replace("\r", "\\r").replace("\n", "\\n")


def os_error_text(exc: OSError) -> str:
    """An OSError as `'path': reason` (or the reason alone where it names no path)."""
    reason = exc.strerror or str(exc)
    if exc.filename is None:
        return reason
    if exc.filename == STDOUT:
        return f"cannot write {STDOUT}: {reason}"
    return f"{str(exc.filename)!r}: {reason}"


#: How an error of standard output is named.
STDOUT = "standard output"


class _GuardedStream:
    """sys.stdout whose errors (other than a closed pipe: SIGPIPE's 141) name it; when it
    was closed before the start (`>&-`, sys.stdout is None), writing to it is EBADF."""

    def __init__(self, stream: Any) -> None:
        self._stream = stream
        self.error: OSError | None = None  # the first one, reported or not

    def _fail(self, exc: OSError | None = None) -> NoReturn:
        code = exc.errno if exc is not None else errno.EBADF
        reason = exc.strerror if exc is not None else "it is closed"
        error = OSError(code, reason or os.strerror(code or errno.EIO), STDOUT)
        self.error = self.error or error
        raise error from None

    def write(self, text: str) -> int:
        if self._stream is None:
            self._fail()
        try:
            return int(self._stream.write(text))
        except BrokenPipeError:
            raise
        except OSError as exc:
            self._fail(exc)

    def flush(self) -> None:
        if self._stream is None:
            return
        try:
            self._stream.flush()
        except BrokenPipeError:
            raise
        except OSError as exc:
            self._fail(exc)

    def __getattr__(self, name: str) -> Any:
        if self._stream is None:
            raise io.UnsupportedOperation(f"{STDOUT} is closed")
        return getattr(self._stream, name)


@contextlib.contextmanager
def _guarded_stdout() -> Iterator[_GuardedStream]:
    saved = sys.stdout
    guard = _GuardedStream(saved)
    sys.stdout = guard
    try:
        yield guard
    finally:
        sys.stdout = saved


def _raise_terminated(signum: int, frame: FrameType | None) -> None:
    raise Terminated


@contextlib.contextmanager
def _sigterm_raises() -> Iterator[None]:
    """SIGTERM raises Terminated in the main thread while a command runs (module docstring)."""
    if threading.current_thread() is not threading.main_thread():
        yield  # only the main thread may set handlers; the embedding program owns signals
        return
    previous = signal.signal(signal.SIGTERM, _raise_terminated)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, signal.SIG_DFL if previous is None else previous)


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
    except OSError as exc:
        if exc.filename != STDOUT:  # not the guarded output of `main`: not ours to report
            raise
        _discard_stdout()
        print(one_line(f"hexa-pin: error: {os_error_text(exc)}"), file=sys.stderr)
        return 2


def _discard_stdout() -> None:
    """Point stdout at /dev/null, so that the interpreter's flush at exit cannot fail again."""
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError):  # replaced by a capturing object, or closed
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
        status = int(args.func(args))
        sys.stdout.flush()  # a full or closed output must be this command's error, below
        return status
    except HexaPinError as exc:
        print(one_line(f"hexa-pin {args.command}: error: {exc}"), file=sys.stderr)
        return 2
    except BrokenPipeError:
        raise
    except OSError as exc:  # at the edge: a full disk, a failing or closed standard output
        if exc.filename == STDOUT:
            _discard_stdout()  # what it still buffers would fail again at exit
        print(one_line(f"hexa-pin {args.command}: error: {os_error_text(exc)}"),
              file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:
        status, word = interruption(exc)
        print(f"hexa-pin {args.command}: {word}", file=sys.stderr)
        return status


if __name__ == "__main__":
    raise SystemExit(main())
