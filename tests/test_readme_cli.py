"""The README's CLI reference is the text `--help` prints (tools/readme_cli.py)."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def _tool():
    spec = importlib.util.spec_from_file_location("readme_cli", ROOT / "tools" / "readme_cli.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_reference_lists_every_subcommand():
    from hexa_pin.cli import build_parser

    tool = _tool()
    text = tool.reference()
    for name in tool._subparsers(build_parser()):
        assert f"### `hexa-pin {name}`" in text
    assert "usage: hexa-pin reproduce" in text


def test_update_replaces_only_the_section():
    tool = _tool()
    doc = f"intro\n{tool.START}\nold text\n{tool.END}\noutro\n"
    new = tool.updated(doc)
    assert new.startswith(f"intro\n{tool.START}\n") and new.endswith(f"{tool.END}\noutro\n")
    assert "old text" not in new
    assert tool.updated(new) == new


def test_readme_cli_reference_matches_help():
    readme = ROOT / "README.md"
    text = readme.read_text(encoding="utf-8") if readme.exists() else ""
    tool = _tool()
    if tool.split(text) is None:
        if re.search(r"^#+\s*CLI reference", text, flags=re.MULTILINE | re.IGNORECASE):
            pytest.fail(f"README has a 'CLI reference' heading but no {tool.START} ... "
                        f"{tool.END} markers; add them and run python tools/readme_cli.py")
        pytest.skip("README has no CLI reference section yet (no markers)")
    assert tool.updated(text) == text, (
        "README's CLI reference differs from --help: run python tools/readme_cli.py")
