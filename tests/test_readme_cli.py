"""The README's command table is what the parser holds (tools/readme_cli.py)."""

from __future__ import annotations

import argparse
import re
from pathlib import Path

import pytest

from hexa_pin.cli import build_parser

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"


def _subcommands(parser: argparse.ArgumentParser) -> argparse._SubParsersAction:
    (action,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return action


def test_table_has_one_row_per_subcommand_with_its_help_and_options(tool):
    text = tool("readme_cli").reference()
    rows = [line for line in text.splitlines() if line.startswith("| `hexa-pin")]
    action = _subcommands(build_parser())
    assert len(rows) == 1 + len(action.choices)  # the top-level row, then one per subcommand
    helps = {a.dest: a.help for a in action._choices_actions}
    for name, sub in action.choices.items():
        (row,) = [r for r in rows if r.startswith(f"| `hexa-pin {name}` |")]
        assert helps[name] and helps[name] in row
        for opt in (s for a in sub._actions for s in a.option_strings):
            if opt not in ("-h", "--help"):
                assert f"`{opt}`" in row or f"/{opt}`" in row or f"`{opt}/" in row, (name, opt)


def test_update_replaces_only_the_section(tool):
    readme_cli = tool("readme_cli")
    doc = f"intro\n{readme_cli.START}\nold text\n{readme_cli.END}\noutro\n"
    new = readme_cli.updated(doc)
    assert new.startswith(f"intro\n{readme_cli.START}\n")
    assert new.endswith(f"{readme_cli.END}\noutro\n")
    assert "old text" not in new
    assert readme_cli.updated(new) == new


def test_readme_table_matches_the_parser(tool):
    text = README.read_text(encoding="utf-8")
    readme_cli = tool("readme_cli")
    markers = f"{readme_cli.START} ... {readme_cli.END}"
    assert readme_cli.split(text) is not None, f"README lacks {markers}"
    assert readme_cli.updated(text) == text, (
        "README's command table differs from the parser: run python tools/readme_cli.py")


#: What each change puts in the regenerated table.
CHANGED_ROW_TEXT = {"option": "`--new-option`", "subcommand": "`hexa-pin new-command`",
                    "option-renamed": "`--grid-of-maps`", "subcommand-renamed": "`hexa-pin draw`"}


def _with_extra(kind: str):
    """build_parser with one change a developer might make without regenerating."""

    def build() -> argparse.ArgumentParser:
        parser = build_parser()
        action = _subcommands(parser)
        if kind == "option":
            action.choices["verify"].add_argument("--new-option")
        elif kind == "subcommand":
            action.add_parser("new-command", help="a command the README does not list")
        elif kind == "subcommand-renamed":
            action.choices = {("draw" if k == "plot" else k): v for k, v in action.choices.items()}
        elif kind == "option-renamed":
            plot = action.choices["plot"]
            (act,) = [a for a in plot._actions if "--map-grid" in a.option_strings]
            act.option_strings = ["--grid-of-maps"]
        return parser

    return build


@pytest.mark.parametrize("kind", list(CHANGED_ROW_TEXT))
def test_check_fails_when_the_parser_changes_without_regenerating(tool, tmp_path, monkeypatch,
                                                                  capsys, kind):
    readme_cli = tool("readme_cli")
    copy = tmp_path / "README.md"
    copy.write_text(README.read_text(encoding="utf-8"), encoding="utf-8")
    assert readme_cli.main([str(copy)]) == 0  # current, whatever the README's own state
    assert readme_cli.main(["--check", str(copy)]) == 0
    monkeypatch.setattr(readme_cli, "build_parser", _with_extra(kind))
    assert readme_cli.main(["--check", str(copy)]) == 1
    assert "differs from the parser" in capsys.readouterr().err
    assert readme_cli.main([str(copy)]) == 0  # regenerating fixes it
    assert readme_cli.main(["--check", str(copy)]) == 0
    assert CHANGED_ROW_TEXT[kind] in copy.read_text(encoding="utf-8")


def _example_gamma(command: str) -> list[float]:
    found = re.findall(rf"^hexa-pin {command} --gamma ([\d.,]+)", README.read_text("utf-8"),
                       flags=re.MULTILINE)
    assert len(found) == 1, f"README: {len(found)} `hexa-pin {command} --gamma` examples"
    return [float(v) for v in found[0].split(",")]


def test_workspace_and_cycle_examples_use_a_design_that_works_under_the_defaults():
    import hexa_pin as hp

    gamma = _example_gamma("workspace")
    assert _example_gamma("cycle") == gamma
    design = hp.Design.from_gamma(gamma)
    room = hp.workspace_volume(design, steps=16, scan=False, reachable=False, inscribed=())
    assert room.usable_volume > 0
    assert hp.cycle_time(design, hp.load_task("standard"), grid=20).feasible
