"""Regenerate the README's CLI reference from `hexa-pin --help` and each subcommand's help.

    python tools/readme_cli.py            # rewrite the section between the markers
    python tools/readme_cli.py --check    # exit 1 if the section differs from --help

The section lies between `<!-- cli-reference:start -->` and `<!-- cli-reference:end -->`.
Help is formatted at a fixed width (`COLUMNS`) so the text does not depend on the terminal.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from hexa_pin.cli import build_parser, pipe_safe

START = "<!-- cli-reference:start -->"
END = "<!-- cli-reference:end -->"
COLUMNS = 100
README = Path(__file__).resolve().parent.parent / "README.md"


@contextmanager
def _columns(width: int) -> Iterator[None]:
    old = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = str(width)
    try:
        yield
    finally:
        if old is None:
            os.environ.pop("COLUMNS", None)
        else:
            os.environ["COLUMNS"] = old


def _subparsers(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


def reference() -> str:
    """The CLI reference as Markdown (without the markers)."""
    with _columns(COLUMNS):
        parser = build_parser()
        parts = [("hexa-pin", parser.format_help())]
        parts += [(f"hexa-pin {name}", sub.format_help())
                  for name, sub in _subparsers(parser).items()]
    lines = []
    for title, text in parts:
        lines += [f"### `{title}`", "", "```text", text.rstrip(), "```", ""]
    return "\n".join(lines)


def split(text: str) -> tuple[str, str, str] | None:
    """(before, section, after) around the markers, or None if they are missing."""
    i, j = text.find(START), text.find(END)
    if i < 0 or j < i:
        return None
    return text[: i + len(START)], text[i + len(START) : j], text[j:]


def updated(text: str) -> str:
    parts = split(text)
    if parts is None:
        raise SystemExit(f"markers {START} ... {END} not found")
    before, _, after = parts
    return f"{before}\n{reference()}{after}"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("readme", nargs="?", type=Path, default=README)
    ap.add_argument("--check", action="store_true", help="only check; exit 1 on drift")
    args = ap.parse_args(argv)
    text = args.readme.read_text(encoding="utf-8")
    new = updated(text)
    if args.check:
        if new != text:
            print(f"{args.readme}: CLI reference differs from --help; run "
                  f"python tools/readme_cli.py", file=sys.stderr)
            return 1
        return 0
    if new != text:
        tmp = args.readme.with_name(f".{args.readme.name}.tmp")
        tmp.write_text(new, encoding="utf-8")
        os.replace(tmp, args.readme)
        print(f"{args.readme}: CLI reference updated")
    return 0


if __name__ == "__main__":
    raise SystemExit(pipe_safe(main))
