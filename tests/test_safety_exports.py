"""Exports have one owner: two `export-urdf` processes writing one package (or one URDF) at
once, the second refused in one line naming the first's pid, exit 2, and the first's output
intact. Real processes: the first is paused (SIGSTOP) while it holds its lock."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from safety_util import END_TIMEOUT_S, START_TIMEOUT_S, cli, leftovers

from hexa_pin.io.locks import file_lock_path
from hexa_pin.io.package_files import MANIFEST

#: Times the race is tried before the test gives up: the first export may end between the
#: moment its lock is seen and the moment it is paused (then it is tried again).
ATTEMPTS = 5


def _holding(proc: subprocess.Popen, lock: Path) -> bool:
    try:
        return lock.read_text().strip() == str(proc.pid)
    except OSError:
        return False


def _paused_holder(argv: list[str], lock: Path) -> subprocess.Popen | None:
    """The first export, paused while it holds `lock`; None if it ended before (it is then
    waited for, and its output removed by the caller)."""
    proc = cli(argv)
    deadline = time.monotonic() + START_TIMEOUT_S
    while not _holding(proc, lock):
        assert proc.poll() is None or proc.returncode == 0, proc.stderr.read()
        if proc.poll() is not None:
            return None
        assert time.monotonic() < deadline, "the first export never took its lock"
        time.sleep(0.002)
    os.kill(proc.pid, signal.SIGSTOP)
    if _holding(proc, lock):  # paused before letting go: it holds the lock still
        return proc
    os.kill(proc.pid, signal.SIGCONT)
    proc.wait(timeout=END_TIMEOUT_S)
    return None


def _race(argv: list[str], lock: Path, outputs: list[Path]
          ) -> tuple[int, subprocess.CompletedProcess]:
    """(the first's pid, the second's result) of two concurrent exports of `argv`."""
    for _ in range(ATTEMPTS):
        first = _paused_holder(argv, lock)
        if first is None:  # too quick: its outputs removed, tried again
            subprocess.run(["rm", "-rf", *map(str, outputs)], check=True)
            continue
        try:
            env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
            second = subprocess.run([sys.executable, "-m", "hexa_pin.cli", *argv], env=env,
                                    capture_output=True, text=True, timeout=START_TIMEOUT_S)
        finally:
            os.kill(first.pid, signal.SIGCONT)
        assert first.wait(timeout=END_TIMEOUT_S) == 0, first.stderr.read()
        return first.pid, second
    pytest.fail(f"the first export ended before it could be paused, {ATTEMPTS} times")


@pytest.mark.slow
def test_a_second_package_export_into_one_folder_is_refused(tmp_path: Path) -> None:
    folder = tmp_path / "pkg"
    argv = ["export-urdf", "--package", str(folder)]
    pid, second = _race(argv, file_lock_path(folder), [folder])
    err = second.stderr.strip()
    assert second.returncode == 2, err
    assert err.count("\n") == 0 and f"in use by process {pid}" in err, err
    assert (folder / MANIFEST).is_file() and (folder / "urdf" / "hexa.urdf").is_file()
    assert leftovers(tmp_path) == [] and leftovers(folder) == []


@pytest.mark.slow
def test_a_second_urdf_export_to_one_file_is_refused(tmp_path: Path) -> None:
    urdf = tmp_path / "hexa.urdf"
    argv = ["export-urdf", "-o", str(urdf), "--mjcf", str(tmp_path / "hexa.xml")]
    made = [urdf, tmp_path / "hexa.closures.yaml", tmp_path / "hexa.xml"]
    pid, second = _race(argv, file_lock_path(urdf), made)
    err = second.stderr.strip()
    assert second.returncode == 2, err
    assert err.count("\n") == 0 and f"in use by process {pid}" in err, err
    assert urdf.is_file() and (tmp_path / "hexa.xml").is_file()
    assert leftovers(tmp_path) == []
