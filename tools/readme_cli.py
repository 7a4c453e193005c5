"""Regenerate the README's command table from the `hexa-pin` parser.

    python tools/readme_cli.py            # rewrite the table between the markers
    python tools/readme_cli.py --check    # exit 1 if the table differs from the parser

The table lies between `<!-- cli-reference:start -->` and `<!-- cli-reference:end -->`: one
row per subcommand with its name, its one-line help and the names of its options, so that a
subcommand or an option added or renamed without regenerating fails the check. The full
help stays where it is current by construction: `hexa-pin <command> --help`.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from hexa_pin.cli import build_parser, pipe_safe

START = "<!-- cli-reference:start -->"
END = "<!-- cli-reference:end -->"
README = Path(__file__).resolve().parent.parent / "README.md"


def _subparsers(parser: argparse.ArgumentParser) -> dict[str, tuple[str, argparse.ArgumentParser]]:
    """{name: (one-line help, parser)} of the parser's subcommands, in `--help` order."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            helps = {a.dest: a.help or "" for a in action._choices_actions}
            return {name: (helps.get(name, ""), sub) for name, sub in action.choices.items()}
    return {}


def option_names(parser: argparse.ArgumentParser) -> list[str]:
    """Every argument's name as a user types it (`-o/--output`, `RUN_DIR`), without --help."""
    names = []
    for action in parser._actions:
        if isinstance(action, argparse._HelpAction | argparse._SubParsersAction):
            continue
        if action.option_strings:
            names.append("/".join(action.option_strings))
        else:
            metavar = action.metavar if isinstance(action.metavar, str) else None
            names.append(metavar or action.dest.upper())
    return names


def _cell(text: str) -> str:
    return " ".join(text.split()).replace("|", "\\|")


def reference() -> str:
    """The command table as Markdown (without the markers)."""
    parser = build_parser()
    rows = [("hexa-pin", parser.description or "", option_names(parser))]
    rows += [(f"hexa-pin {name}", text, option_names(sub))
             for name, (text, sub) in _subparsers(parser).items()]
    lines = ["| command | what it does | options |", "|---|---|---|"]
    for name, text, options in rows:
        lines.append(f"| `{name}` | {_cell(text)} | {' '.join(f'`{o}`' for o in options)} |")
    return "\n".join(lines) + "\n"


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
            print(f"{args.readme}: command table differs from the parser; run "
                  f"python tools/readme_cli.py", file=sys.stderr)
            return 1
        return 0
    if new != text:
        tmp = args.readme.with_name(f".{args.readme.name}.tmp")
        tmp.write_text(new, encoding="utf-8")
        os.replace(tmp, args.readme)
        print(f"{args.readme}: command table updated")
    return 0


if __name__ == "__main__":
    raise SystemExit(pipe_safe(main))
