"""The Delta's description package as other loaders read it, as the Hexa's is read."""

from __future__ import annotations

from pathlib import Path

import mujoco
import pinocchio as pin
import pytest

from hexa_pin.families.delta.design import DEFAULT_DELTA
from hexa_pin.families.delta.package import MJCF, write_package


@pytest.mark.parametrize("mount", ["ceiling", "floor"])
def test_pinocchios_mjcf_parser_reads_the_delta_package(tmp_path: Path, mount: str) -> None:
    folder = write_package(DEFAULT_DELTA, tmp_path / "delta", mount=mount)
    mj = mujoco.MjModel.from_xml_path(str(folder / MJCF))
    model = pin.buildModelFromMJCF(str(folder / MJCF))
    assert model.nq == mj.nq and model.nv == mj.nv
