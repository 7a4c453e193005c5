"""The READMEs: the user's stays short and in its order, the links of both resolve, every
tool has its section of measurements, and every block marked as generated has a generator."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
TOOLS_README = ROOT / "tools" / "README.md"

#: The README is for users and read in one sitting; measurements and engineering notes go to
#: tools/README.md, which has no limit.
README_MAX_LINES = 300

#: The README's sections, in this order (other sections may sit between them).
SECTIONS = ("Install and run", "What it checks", "Commands", "Using it from Python",
            "Conventions", "Promises", "Layout", "Measurements")

#: Marked blocks and the tool that writes them; a test of that tool checks the block
#: (tests/test_readme_cli.py). A marker not listed here marks a block nothing generates.
GENERATED = {"cli-reference": "tools/readme_cli.py"}


def _text(path: Path) -> str:
    return path.read_text(encoding="utf-8")


def test_readme_is_short():
    lines = _text(README).count("\n")
    assert lines <= README_MAX_LINES, (
        f"README.md has {lines} lines (at most {README_MAX_LINES}): move measurements and "
        "engineering notes to tools/README.md")


def test_readme_sections_in_order():
    headings = re.findall(r"^## (.+)$", _text(README), flags=re.MULTILINE)
    found = [h for h in headings if h in SECTIONS]
    assert found == list(SECTIONS), headings


def test_readme_test_command_is_the_one_ci_runs():
    ci = _text(ROOT / ".ci" / "run").strip().splitlines()[-1]
    assert ci == 'pip install -e ".[test]" && ruff check . && mypy && pytest'
    assert f"\n{ci}\n" in _text(README)
    assert "\npip install -e . && hexa-pin reproduce\n" in _text(README)


def _links(path: Path) -> list[str]:
    return [t for t in re.findall(r"\]\(([^)\s]+)\)", _text(path))
            if not re.match(r"[a-z]+:", t) and not t.startswith("#")]


def test_links_resolve():
    for doc in (README, TOOLS_README):
        links = _links(doc)
        assert links, f"{doc.name} links nothing (the check would pass vacuously)"
        missing = [t for t in links if not (doc.parent / t.split("#")[0]).exists()]
        assert not missing, f"{doc.relative_to(ROOT)}: missing {missing}"


def test_every_figure_is_shown():
    shown = {(d.parent / t).resolve() for d in (README, TOOLS_README) for t in _links(d)}
    unused = [p.name for p in sorted((ROOT / "tools" / "figures").glob("*.png"))
              if p.resolve() not in shown]
    assert not unused, f"figures no README shows: {unused}"


def test_every_tool_has_a_section():
    # a section may cover several tools: "## a.py, b.py"
    headings = {name for heading in re.findall(r"^## (.+)$", _text(TOOLS_README), flags=re.M)
                for name in heading.split(", ")}
    tools = sorted(p.name for p in (ROOT / "tools").glob("*.py"))
    assert tools and not [t for t in tools if t not in headings], (
        f"tools without a '## <tool>' section in tools/README.md: "
        f"{[t for t in tools if t not in headings]}")


def test_marked_blocks_have_a_generator():
    for doc in (README, TOOLS_README):
        text = _text(doc)
        starts = re.findall(r"<!--\s*([\w-]+):start\s*-->", text)
        ends = re.findall(r"<!--\s*([\w-]+):end\s*-->", text)
        assert starts == ends, f"{doc.name}: unpaired markers {starts} / {ends}"
        unknown = [m for m in starts if m not in GENERATED]
        assert not unknown, (f"{doc.name}: blocks {unknown} are marked as generated but no "
                             "tool generates them; drop the markers or add a tool and a test")
        for tool in GENERATED.values():
            assert (ROOT / tool).is_file(), tool
    assert "cli-reference" in re.findall(r"<!--\s*([\w-]+):start", _text(README))


def test_no_machine_paths():
    for doc in (README, TOOLS_README):
        found = re.findall(r"(?<![\w.])/(?:work|tmp|home|root|Users)/\S*", _text(doc))
        assert not found, f"{doc.name}: machine paths {found}"
