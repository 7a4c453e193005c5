"""`--force` replaces regular files only: a FIFO or a symbolic link at an output's path (as
stand-ins for a device node) is refused in one line and left as it was."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest
from safety_util import one_line_error, tiny_run

from hexa_pin.cli import main


def _fifo(path: Path) -> Path:
    os.mkfifo(path)
    return path


def _is_fifo(path: Path) -> bool:
    return stat.S_ISFIFO(os.lstat(path).st_mode)


@pytest.mark.parametrize("option", ["-o", "--mjcf"])
def test_export_urdf_refuses_a_fifo_even_with_force(option, tmp_path, capsys) -> None:
    urdf, xml = tmp_path / "h.urdf", tmp_path / "h.xml"
    fifo = _fifo(urdf if option == "-o" else xml)
    assert main(["export-urdf", "-o", str(urdf), "--mjcf", str(xml), "--force"]) == 2
    err = one_line_error(capsys, "export-urdf")
    assert "FIFO" in err and "regular file" in err, err
    assert _is_fifo(fifo)
    assert sorted(p.name for p in tmp_path.iterdir()) == [fifo.name]  # nothing else written


@pytest.mark.parametrize("dangling", [False, True])
def test_export_urdf_refuses_a_symbolic_link(dangling, tmp_path, capsys) -> None:
    target = tmp_path / "elsewhere.urdf"
    if not dangling:
        target.write_text("the user's own file\n")
    link = tmp_path / "h.urdf"
    link.symlink_to(target)
    argv = ["export-urdf", "-o", str(link)]
    assert main([*argv, "--force"] if not dangling else argv) == 2
    err = one_line_error(capsys, "export-urdf")
    assert "symbolic link" in err and str(target) in err, err
    assert link.is_symlink() and os.readlink(link) == str(target)
    assert dangling or target.read_text() == "the user's own file\n"


@pytest.mark.parametrize("name", ["pareto.csv", "run.json"])
def test_optimize_force_refuses_a_run_file_that_is_not_regular(name, tmp_path, capsys) -> None:
    out = tiny_run(tmp_path / "run")
    (out / name).unlink()
    fifo = _fifo(out / name)
    capsys.readouterr()
    assert main(["optimize", "--out", str(out), "--force", "--evaluations", "300",
                 "--grid", "2", "--quiet"]) == 2
    assert "FIFO" in one_line_error(capsys, "optimize")
    assert _is_fifo(fifo)
