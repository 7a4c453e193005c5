"""I/O failures at the edge are one line naming the path and the reason, exit 2, and leave
nothing half-written: a full disk while writing outputs, a standard output that is full
(/dev/full) or closed."""

from __future__ import annotations

import errno
import os
import subprocess
import sys
from pathlib import Path

import pytest
from safety_util import one_line_error, tiny_run

from hexa_pin.cli import main

COMMANDS = {
    "indices": ["indices", "--grid", "2"],
    "help": ["optimize", "--help"],
    "export-urdf": ["export-urdf", "-o", "{tmp}/h.urdf"],
    "optimize": ["optimize", "--out", "{tmp}/run", "--evaluations", "300", "--algorithm",
                 "bees", "--grid", "2", "--quiet"],
}


def _run_cli(argv: list[str], tmp: Path, stdout: str) -> subprocess.CompletedProcess:
    argv = [a.replace("{tmp}", str(tmp)) for a in argv]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    cmd = [sys.executable, "-m", "hexa_pin.cli", *argv]
    if stdout == "full":
        with open("/dev/full", "w") as full:
            return subprocess.run(cmd, env=env, stdout=full, stderr=subprocess.PIPE, text=True)
    return subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                          text=True, preexec_fn=lambda: os.close(1))  # started with no stdout


@pytest.mark.slow
@pytest.mark.parametrize("stdout", ["full", "closed"])
@pytest.mark.parametrize("command", list(COMMANDS))
def test_a_full_or_closed_standard_output_is_one_line_exit_2(command, stdout, tmp_path) -> None:
    run = _run_cli(COMMANDS[command], tmp_path, stdout)
    err = run.stderr.strip()
    assert run.returncode == 2, err
    assert err.count("\n") == 0 and "error: cannot write standard output" in err, err
    assert ("No space left on device" if stdout == "full" else "closed") in err, err


def _disk_full(monkeypatch: pytest.MonkeyPatch) -> None:
    """From now on, syncing a written file fails as on a full disk."""
    def full(fd: int) -> None:
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(os, "fsync", full)


def _temporaries(folder: Path) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*")
                  if p.name.endswith((".tmp", ".lock")))


def test_a_full_disk_during_optimize_is_one_line(tmp_path, monkeypatch, capsys) -> None:
    out = tmp_path / "run"
    _disk_full(monkeypatch)
    assert main(["optimize", "--out", str(out), "--evaluations", "150", "--grid", "2",
                 "--quiet"]) == 2
    err = one_line_error(capsys, "optimize")
    assert "No space left on device" in err and str(out / "run.json") in err, err
    assert sorted(p.name for p in out.iterdir()) == []  # nothing half-written


@pytest.mark.slow
def test_a_full_disk_during_plot_writes_no_figure(tmp_path, monkeypatch, capsys) -> None:
    run = tiny_run(tmp_path / "run")
    _disk_full(monkeypatch)
    capsys.readouterr()
    assert main(["plot", str(run), "--out", str(tmp_path / "figs"), "--map-grid", "3"]) == 2
    err = one_line_error(capsys, "plot")
    assert "No space left on device" in err and str(tmp_path / "figs") in err, err
    assert sorted(p.name for p in (tmp_path / "figs").iterdir()) == []


def test_a_full_disk_during_reproduce_is_one_line(tmp_path, monkeypatch, capsys) -> None:
    out = tmp_path / "report"
    _disk_full(monkeypatch)
    argv = ["reproduce", "--quick", "--quiet", "--layout", "radial", "--mode", "minus",
            "--interference", "paper", "--workers", "1", "--out", str(out)]
    assert main(argv) == 2
    err = one_line_error(capsys, "reproduce")
    assert "No space left on device" in err and str(out) in err, err
    assert _temporaries(out) == []
    assert not (out / "report.json").exists()
