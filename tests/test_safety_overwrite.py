"""No overwrite without --force: `plot --out DIR` refuses to replace a user's files of the
names it writes (and writes none of its figures then); with --force it replaces regular
files only."""

from __future__ import annotations

from pathlib import Path

import pytest
from safety_util import one_line_error, tiny_run

from hexa_pin.cli import main


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tiny_run(tmp_path_factory.mktemp("overwrite") / "run")


@pytest.mark.slow
def test_plot_refuses_to_replace_a_file_of_the_same_name(run_dir, tmp_path, capsys) -> None:
    dest = tmp_path / "figs"
    dest.mkdir()
    mine = dest / "hypervolume.svg"
    mine.write_text("the user's own drawing\n")
    argv = ["plot", str(run_dir), "--out", str(dest), "--map-grid", "3"]
    capsys.readouterr()
    assert main(argv) == 2
    err = one_line_error(capsys, "plot")
    assert "hypervolume.svg" in err and "--force" in err, err
    assert mine.read_text() == "the user's own drawing\n"
    assert sorted(p.name for p in dest.iterdir()) == ["hypervolume.svg"]  # none written
    assert main([*argv, "--force"]) == 0
    assert mine.read_bytes().startswith(b"<?xml")


@pytest.mark.slow
def test_plot_twice_into_its_default_folder_needs_force(run_dir, capsys) -> None:
    argv = ["plot", str(run_dir), "--map-grid", "3"]
    assert main(argv) == 0
    before = {p.name: p.read_bytes() for p in (run_dir / "figures").iterdir()}
    capsys.readouterr()
    assert main(argv) == 2
    assert "--force" in one_line_error(capsys, "plot")
    assert main([*argv, "--force"]) == 0
    assert {p.name: p.read_bytes() for p in (run_dir / "figures").iterdir()} == before


def test_plot_force_refuses_a_figure_that_is_a_link(run_dir, tmp_path, capsys) -> None:
    dest = tmp_path / "figs"
    dest.mkdir()
    mine = tmp_path / "mine.png"
    mine.write_bytes(b"not a figure of hexa-pin")
    (dest / "fig06_front.png").symlink_to(mine)
    capsys.readouterr()
    assert main(["plot", str(run_dir), "--out", str(dest), "--map-grid", "3", "--force"]) == 2
    assert "symbolic link" in one_line_error(capsys, "plot")
    assert mine.read_bytes() == b"not a figure of hexa-pin"
    assert sorted(p.name for p in dest.iterdir()) == ["fig06_front.png"]
