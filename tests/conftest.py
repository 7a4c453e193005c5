"""Fixtures shared by the test modules; the helpers they call are in helpers.py."""

from __future__ import annotations

import importlib
from collections.abc import Callable
from types import ModuleType

import numpy as np
import pytest

# test_model_package.py (another engineer's, new) still imports these two from conftest;
# they live in helpers.py, and this line goes once it imports them from there.
from helpers import TOOLS, assert_close, sample_poses  # noqa: F401

from hexa_pin.families.hexa.design import Design, random_designs


@pytest.fixture()
def tool(monkeypatch: pytest.MonkeyPatch) -> Callable[[str], ModuleType]:
    """Imports a script of tools/ by name, as `python tools/<name>.py` would find its imports."""
    monkeypatch.syspath_prepend(str(TOOLS))
    return importlib.import_module


@pytest.fixture(params=["radial", "tangential"])
def layout(request) -> str:
    return request.param


@pytest.fixture
def designs(layout) -> list[Design]:
    """Four random designs in the paper's ranges that reach the centre of the workspace."""
    from hexa_pin.families.hexa.kinematics import inverse_kinematics

    rng = np.random.default_rng(12345)
    out: list[Design] = []
    while len(out) < 4:
        d = random_designs(rng, 1, layout=layout)[0]
        if inverse_kinematics(d, [0.0, 0.0, 0.3])[1]:
            out.append(d)
    return out


@pytest.fixture(scope="session")
def quick(tmp_path_factory):
    """`hexa-pin reproduce --quick` made once for the session: (exit status, its folder, its
    report.json), read by the reproduce and plot tests (which write only elsewhere)."""
    import json

    from hexa_pin.cli import main

    out = tmp_path_factory.mktemp("repro") / "report"
    code = main(["reproduce", "--quick", "--quiet", "--out", str(out)])
    return code, out, json.loads((out / "report.json").read_text())


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Under pytest-xdist (`--dist loadgroup`), the tests that read the session's `quick`
    report run in one worker, so that the report is made once, not once per worker; the
    browser tests run in one worker too, so that two software-rendered Chromiums never
    share the two cores (their animation check waits for frames)."""
    for item in items:
        if "quick" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.xdist_group("quick"))
        elif item.get_closest_marker("browser") is not None:
            item.add_marker(pytest.mark.xdist_group("browser"))
