"""The README's Python example runs as printed, and its numbers agree across its routes."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import numpy as np

import hexa_pin

README = Path(__file__).resolve().parents[1] / "README.md"

#: The example's batched call (compiled kernel, mirror pairs) against its one-design call
#: (numpy reference, every pose): the same formulas in another order, as in test_indices.
ROUTES_AGREE = 1e-10


def _example() -> str:
    text = README.read_text(encoding="utf-8")
    section = text.split("## Using it from Python", 1)[1]
    match = re.search(r"```python\n(.*?)```", section, re.S)
    assert match, "no python block under 'Using it from Python'"
    return match.group(1)


def test_readme_python_example_runs_and_agrees(capsys):
    ns: dict[str, Any] = {}
    exec(compile(_example(), "README.md", "exec"), ns)
    capsys.readouterr()
    d, res = ns["d"], ns["res"]
    assert isinstance(d, hexa_pin.Design)
    one = hexa_pin.global_indices(d)
    assert abs(res.eta_J[0] - one.eta_J) <= ROUTES_AGREE
    assert abs(res.eta_M[0] - one.eta_M) <= ROUTES_AGREE
    boxed = ns["r"]
    assert boxed.workspace.size == 7**3 * 9
    corners = ([-0.03, -0.03, 0.27], [0.03, 0.03, 0.33])
    assert np.allclose(boxed.workspace.bounds, corners)


def test_public_names_resolve():
    for name in hexa_pin.__all__:
        assert getattr(hexa_pin, name) is not None, name


def test_the_user_model_shown_is_the_example_file():
    """The README's model block is examples/hexa_model.py's class, line by line (comments
    aside), so that what a user copies is what `verify --model` runs."""
    text = README.read_text(encoding="utf-8")
    block = re.search(r"```python\n(class Design60:.*?)```", text, re.S)
    assert block, "no user-model block in the README"
    example = (README.parent / "examples" / "hexa_model.py").read_text(encoding="utf-8")
    lines = {line.split("  #", 1)[0].strip() for line in example.splitlines()}
    for line in block.group(1).splitlines():
        code = line.split("  #", 1)[0].strip()
        assert code in lines, f"README's {code!r} is not in examples/hexa_model.py"
