"""Every reference resolves: a file or a Markdown section that a docstring, a comment or a
Markdown file cites exists in the repository.

A cited file is a path into one of the repository's folders (`docs/derivations.md`,
`checks/motion.py`) or a bare name of a document or source (`hexa.urdf.xacro`,
`conftest.py`); it resolves when some repository file's path ends with it. Names of what
hexa-pin writes (`robot.yaml`, `ws.png`) are outputs, and placeholders (`FILE.py`) name no
file: neither is a citation. A cited section is a heading's text after its file (`README,
"Conventions"`, `tools/README.md "bench_cycle.py"`) or a heading's GitHub anchor
(`docs/conventions.md#frames`, a Markdown file's own `#layout`). A cited name of the package
(`hexa_pin.checks.verify_mujoco.mujoco_rows`) imports and has the attributes it names.
"""

from __future__ import annotations

import ast
import importlib
import io
import re
import tokenize
from functools import cache
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: Where the cited and citing files live (run folders, caches and build output are not).
TREES = ("hexa_pin", "tests", "tools", "docs", "models", ".ci")
#: Files hexa-pin writes, named in docstrings as outputs, not cited as repository files.
OUTPUT_NAMES = {"REPORT.md", "table.md"}

SUFFIXES = "md|py|yaml|xacro|toml|html|js|png"
FILE = re.compile(rf"(?<![\w/.-])((?:\.{{0,2}}/)?(?:[\w.-]+/)*[\w-][\w.-]*\.(?:{SUFFIXES}))"
                  r"(?![\w/-])")
SECTION = re.compile(r"\b((?:[\w.-]+/)*[\w.-]+\.md|README)\)?,?\s+\"([^\"]+)\"")
DOTTED = re.compile(r"(?<![\w.])hexa_pin(?:\.\w+)+")
ANCHOR = re.compile(r"\b((?:[\w.-]+/)*[\w.-]+\.md)#([\w-]+)|\]\(#([\w-]+)\)")


def sources() -> list[Path]:
    found = [ROOT / "README.md"]
    for tree in TREES:
        found += [p for p in sorted((ROOT / tree).rglob("*"))
                  if p.suffix in (".py", ".md") and "__pycache__" not in p.parts]
    return found


@cache
def repo_files() -> tuple[str, ...]:
    """Every file's path from the repository's root, as text."""
    files = [p for p in ROOT.glob("*") if p.is_file()]
    files += [p for t in TREES for p in (ROOT / t).rglob("*") if p.is_file()]
    return tuple(p.relative_to(ROOT).as_posix() for p in files)


@cache
def repo_folders() -> frozenset[str]:
    return frozenset(p.name for t in TREES for p in (ROOT / t).rglob("*") if p.is_dir()) \
        | set(TREES)


def is_citation(name: str) -> bool:
    """A path into a repository folder, or a bare name of a document or source; not a
    placeholder (a source's stem in capitals, `FILE.py`, or any stem of one letter, `a.py`;
    documents are named in capitals, `README.md`)."""
    stem, _, suffix = name.rsplit("/", 1)[-1].partition(".")
    if re.fullmatch(r"[a-z]", stem) or (re.fullmatch(r"[A-Z_]+", stem) and suffix != "md"):
        return False
    first, _, rest = name.lstrip("./").partition("/")
    if rest:
        return first in repo_folders()
    return name.rsplit(".", 1)[-1] in ("md", "py", "xacro", "toml")


def exists(name: str) -> bool:
    tail = name.lstrip("./")
    return (ROOT / tail).exists() or any(f == tail or f.endswith(f"/{tail}") for f in repo_files())


def prose(path: Path) -> str:
    """The text a reader of `path` reads as prose: a Markdown file whole, or a Python file's
    docstrings and comments."""
    text = path.read_text(encoding="utf-8")
    if path.suffix != ".py":
        return text
    parts = [t.string for t in tokenize.generate_tokens(io.StringIO(text).readline)
             if t.type == tokenize.COMMENT]
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef):
            doc = ast.get_docstring(node, clean=False)
            parts += [doc] if doc else []
    return "\n".join(parts)


def slug(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def headings(path: Path) -> set[str]:
    return {m.strip() for m in re.findall(r"^#{1,6} (.+)$", path.read_text(encoding="utf-8"),
                                          flags=re.MULTILINE)}


def resolve(name: str, origin: Path) -> Path | None:
    if name == "README":
        name = "README.md"
    for base in (ROOT, origin.parent):
        if (base / name).exists():
            return base / name
    return None


def dotted_resolves(name: str) -> bool:
    """The longest importable module of `name`, then its attributes, one by one."""
    parts = name.split(".")
    for k in range(len(parts), 0, -1):
        try:
            obj: object = importlib.import_module(".".join(parts[:k]))
        except ImportError:
            continue
        for attr in parts[k:]:
            if not hasattr(obj, attr):
                return False
            obj = getattr(obj, attr)
        return True
    return False


def broken(text: str, origin: Path) -> list[str]:
    """The references in `text` (read in `origin`) that do not resolve, as short notes."""
    text = re.sub(r"\s+", " ", text)
    faults = []
    for name in FILE.findall(text):
        if is_citation(name) and name.rsplit("/", 1)[-1] not in OUTPUT_NAMES \
                and not exists(name):
            faults.append(f"file {name}")
    faults += [f"name {name}" for name in DOTTED.findall(text) if not dotted_resolves(name)]
    for name, section in SECTION.findall(text):
        target = resolve(name, origin)
        if target is None or section.strip() not in headings(target):
            faults.append(f'section {name} "{section}"')
    for name, anchor, own in ANCHOR.findall(text):
        target = origin if own else resolve(name, origin)
        if target is None or (own or anchor) not in {slug(h) for h in headings(target)}:
            faults.append(f"anchor {name}#{own or anchor}")
    return faults


def test_every_cited_file_and_section_exists():
    faults = [f"{p.relative_to(ROOT)}: {f}" for p in sources() for f in broken(prose(p), p)]
    assert not faults, "references that resolve to nothing:\n" + "\n".join(faults)


def test_the_check_sees_what_it_should():
    assert len(sources()) > 100 and "README.md" in {p.name for p in sources()}
    assert "Conventions" in headings(ROOT / "README.md")
    assert slug("Gravity and mounting") == "gravity-and-mounting"


@pytest.mark.parametrize("text", [
    "the model's notes (MODEL.md)",
    "see docs/nowhere.md",
    'measured there (README, "Performance")',
    'tools/README.md "no such tool.py"',
    "[frames](docs/conventions.md#no-such-anchor)",
    "[up](#no-heading-here)",
    "computed by `hexa_pin.families.hexa.kinematics.no_such_function`",
    "see hexa_pin.no_such_module",
])
def test_a_made_up_reference_fails(text):
    assert broken(text, ROOT / "README.md"), text


@pytest.mark.parametrize("text", [
    "the notes (docs/derivations.md) and hexa.urdf.xacro",
    'conventions (README, "Conventions"); tools/README.md, "bench_indices.py"',
    "[gravity](docs/conventions.md#gravity-and-mounting) [layout](#layout)",
    "writes REPORT.md",
    "`verify --model FILE.py:NAME`; a section may cover several tools: \"## a.py, b.py\"",
    "`hexa_pin.checks.verify_mujoco.mujoco_rows` and hexa_pin.families.hexa.kinematics",
])
def test_a_real_reference_passes(text):
    assert not broken(text, ROOT / "README.md"), text


def test_python_prose_is_docstrings_and_comments(tmp_path):
    module = tmp_path / "m.py"
    module.write_text('"""Doc (A.md)."""\nx = "B.md"  # C.md\n\n\ndef f():\n    """D.md"""\n',
                      encoding="utf-8")
    text = prose(module)
    assert all(n in text for n in ("A.md", "C.md", "D.md")) and "B.md" not in text
