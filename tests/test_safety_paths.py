"""Paths that mean nothing are refused: an empty path (it would mean the current folder),
and a run or report folder that holds anything not hexa-pin's (`--out /`, `--out ~`)."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from safety_util import TINY, one_line_error, tiny_run

from hexa_pin.cli import main


@pytest.fixture(scope="module")
def a_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tiny_run(tmp_path_factory.mktemp("paths") / "run")


@pytest.mark.parametrize("argv", [
    ["optimize", "--out", "", *TINY],
    ["optimize", "--resume", "", "--quiet"],
    ["reproduce", "--quick", "--quiet", "--out", ""],
    ["plot", ""],
    ["plot", "{run}", "--out", ""],
    ["export-urdf", "-o", ""],
    ["export-urdf", "-o", "{tmp}/h.urdf", "--mjcf", ""],
    ["indices", "--from", "", "--rank", "1"],
    ["view", "--html", ""],
])
def test_an_empty_path_is_refused(argv, a_run, tmp_path, monkeypatch, capsys) -> None:
    monkeypatch.chdir(tmp_path)  # where an empty path would have written
    shutil.copytree(a_run, tmp_path / "run")
    argv = [a.replace("{run}", str(tmp_path / "run")).replace("{tmp}", str(tmp_path))
            for a in argv]
    capsys.readouterr()
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "an empty path names no" in err, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]


@pytest.mark.parametrize("command", ["optimize", "reproduce"])
def test_a_folder_holding_files_not_ours_is_refused(command, tmp_path, capsys) -> None:
    (tmp_path / "notes.txt").write_text("the user's\n")
    (tmp_path / "photos").mkdir()
    argv = {"optimize": ["optimize", "--out", str(tmp_path), *TINY],
            "reproduce": ["reproduce", "--quick", "--quiet", "--out", str(tmp_path)]}[command]
    for force in ([], ["--force"]):
        assert main([*argv, *force]) == 2
        err = one_line_error(capsys, command)
        assert "notes.txt" in err and "not" in err, err
        assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt", "photos"]


def test_the_root_folder_is_refused(capsys) -> None:
    assert main(["optimize", "--out", "/", *TINY]) == 2
    one_line_error(capsys, "optimize")
