"""`hexa-pin view --workspace`: the usable set's surface drawn beside the robot."""

from __future__ import annotations

from pathlib import Path

import pytest

from hexa_pin.cli import main

#: Radial arms, every pair checked: a design with a usable set of about 2.4e-3 m^3.
GAMMA = "0.2,0.12,100,0.2,0.35"


def _html(tmp_path: Path, *extra: str) -> str:
    out = tmp_path / "scene.html"
    assert main(["view", "--gamma", GAMMA, *extra, "--html", str(out)]) == 0
    return out.read_text(encoding="utf-8")


@pytest.mark.slow
def test_the_surface_is_in_the_scene_only_when_asked(tmp_path: Path, capsys):
    with_surface = _html(tmp_path, "--workspace")
    out = capsys.readouterr().out
    assert "usable workspace: 0.00" in out and "its surface drawn" in out
    (tmp_path / "scene.html").unlink()
    without = _html(tmp_path)
    # the mesh's vertex colours travel as one more packed buffer: the page grows by it
    assert len(with_surface) > len(without) + 10_000


def test_an_empty_usable_set_says_why(tmp_path: Path, capsys):
    out = tmp_path / "scene.html"
    gamma = "0.1912,0.1498,119.9891,0.25,0.4162"  # design 60, every pair: no usable point
    assert main(["view", "--gamma", gamma, "--workspace", "--html", str(out)]) == 0
    assert "usable workspace: 0 m^3 (no usable position" in capsys.readouterr().out
