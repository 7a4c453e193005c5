"""Files that belong together appear together: `export-urdf -o h.urdf --mjcf h.xml` killed
at any moment of its writing leaves the URDF only with its closures and MJCF, and a rerun
without --force completes the set and leaves no temporary file behind."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest
from safety_util import leftovers

from hexa_pin.cli import main

#: Runs `hexa-pin ARGS` with the N-th call of os.FUNCTION ending the process on the spot,
#: as kill -9 would: no exception handler, no clean-up runs.
DIE_AT = """
import os, sys
from hexa_pin.cli import main
name, at, argv = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
real, calls = getattr(os, name), [0]
def die(*args, **kwargs):
    calls[0] += 1
    if calls[0] == at:
        os._exit(9)
    return real(*args, **kwargs)
setattr(os, name, die)
raise SystemExit(main(argv))
"""


def _killed(function: str, at: int, argv: list[str]) -> int:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    run = subprocess.run([sys.executable, "-c", DIE_AT, function, str(at), *argv], env=env,
                         capture_output=True, text=True)
    return run.returncode


@pytest.mark.slow
@pytest.mark.parametrize(("function", "at"),
                         [("fsync", 1), ("fsync", 3), ("replace", 1), ("replace", 2),
                          ("replace", 3)])
def test_export_urdf_killed_midway_leaves_a_whole_set_or_none(function, at, tmp_path) -> None:
    urdf, yaml, xml = tmp_path / "h.urdf", tmp_path / "h.closures.yaml", tmp_path / "h.xml"
    argv = ["export-urdf", "-o", str(urdf), "--mjcf", str(xml)]
    assert _killed(function, at, argv) == 9, "the run was not killed where it should be"
    if urdf.exists():  # the first-named file is moved in last
        assert yaml.exists() and xml.exists()
    assert main(argv) == 0  # the rerun completes what was killed, without --force
    assert urdf.exists() and yaml.exists() and xml.exists()
    assert leftovers(tmp_path) == []
    assert main(argv) == 2  # and a set that is whole is the user's: --force to replace it
