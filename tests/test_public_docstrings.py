"""Every public name (`hexa_pin.__all__`) says what it takes, gives and refuses.

Functions: an Args, a Returns and a Raises section. Classes: at least three lines; those
that check their values (`__post_init__`) list their fields (Fields or Args) and say what
they raise; the exception family's root says what its message holds (Args).
"""

from __future__ import annotations

import inspect

import pytest

import hexa_pin

#: Constants: documented by their `#:` comment where they are defined.
CONSTANTS = {"PAPER_DESIGN_60", "__version__"}
NAMES = [n for n in hexa_pin.__all__ if n not in CONSTANTS]


def sections(doc: str) -> set[str]:
    return {line.strip()[:-1] for line in doc.splitlines() if line.strip().endswith(":")
            and line.strip()[:-1] in ("Args", "Returns", "Raises", "Fields")}


def faults(obj: object) -> list[str]:
    doc = inspect.getdoc(obj) or ""
    found = sections(doc)
    out = [] if len(doc.splitlines()) >= 3 else [f"{len(doc.splitlines())} line(s)"]
    if inspect.isfunction(obj):
        out += [f"no {s}" for s in ("Args", "Returns", "Raises") if s not in found]
    elif isinstance(obj, type) and issubclass(obj, Exception):
        out += [] if "Args" in found else ["no Args (what the message holds)"]
    elif isinstance(obj, type) and hasattr(obj, "__post_init__"):
        out += [] if found & {"Fields", "Args"} else ["no Fields"]
        out += [] if "Raises" in found else ["no Raises"]
    return out


@pytest.mark.parametrize("name", NAMES)
def test_public_name_is_documented(name):
    assert not faults(getattr(hexa_pin, name)), (name, faults(getattr(hexa_pin, name)))


def test_the_check_fails_on_a_thin_docstring():
    def thin(x):
        """Does a thing."""

    class Checked:
        """One line."""

        def __post_init__(self) -> None: ...

    class Thin(Exception):
        """One line."""

    assert faults(thin) == ["1 line(s)", "no Args", "no Returns", "no Raises"]
    assert faults(Checked) == ["1 line(s)", "no Fields", "no Raises"]
    assert faults(Thin) == ["1 line(s)", "no Args (what the message holds)"]
