"""Shared test helpers: seeded designs and poses, one closeness assertion, the tools."""

from __future__ import annotations

import importlib
from collections.abc import Callable
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from hexa_pin.design import Design, random_designs

TOOLS = Path(__file__).resolve().parents[1] / "tools"


@pytest.fixture()
def tool(monkeypatch: pytest.MonkeyPatch) -> Callable[[str], ModuleType]:
    """Imports a script of tools/ by name, as `python tools/<name>.py` would find its imports."""
    monkeypatch.syspath_prepend(str(TOOLS))
    return importlib.import_module


def assert_close(actual, expected, rel: float, what: str = "") -> None:
    """max|a - e| <= rel * max|e| (per call), with a message giving both numbers."""
    a, e = np.asarray(actual, float), np.asarray(expected, float)
    assert a.shape == e.shape, f"{what}: shapes {a.shape} != {e.shape}"
    scale = max(float(np.max(np.abs(e))), np.finfo(float).tiny)
    err = float(np.max(np.abs(a - e))) / scale
    assert err <= rel, f"{what}: relative error {err:.3e} > {rel:.1e}"


def sample_poses(design: Design, rng: np.random.Generator, count: int, tilt_deg: float = 0.0):
    """Reachable, regular poses in the paper's cube, optionally tilted up to `tilt_deg`."""
    from hexa_pin.geometry import Geometry
    from hexa_pin.indices import regular_mask
    from hexa_pin.kinematics import leg_state

    pos = rng.uniform([-0.05, -0.05, 0.25], [0.05, 0.05, 0.35], size=(4 * count, 3))
    if tilt_deg > 0:
        axis = rng.normal(size=(4 * count, 3))
        axis /= np.linalg.norm(axis, axis=1, keepdims=True)
        angle = np.deg2rad(rng.uniform(0, tilt_deg, size=(4 * count, 1)))
        rot = Rotation.from_rotvec(axis * angle).as_matrix()
    else:
        rot = np.broadcast_to(np.eye(3), (4 * count, 3, 3)).copy()
    geom = Geometry.of(design)
    ok = regular_mask(geom, leg_state(geom, pos, rot))
    pos, rot = pos[ok][:count], rot[ok][:count]
    assert len(pos) == count, "not enough reachable poses sampled"
    return pos, rot


@pytest.fixture(params=["radial", "tangential"])
def layout(request) -> str:
    return request.param


@pytest.fixture
def designs(layout) -> list[Design]:
    """Four random designs in the paper's ranges that reach the centre of the workspace."""
    from hexa_pin.kinematics import inverse_kinematics

    rng = np.random.default_rng(12345)
    out: list[Design] = []
    while len(out) < 4:
        d = random_designs(rng, 1, layout=layout)[0]
        if inverse_kinematics(d, [0.0, 0.0, 0.3])[1]:
            out.append(d)
    return out
