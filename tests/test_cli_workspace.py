"""`hexa-pin workspace`: the table, --json, --plot, --html, a design from a run, bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from hexa_pin.cli import main
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60

GAMMA = ",".join(str(v) for v in PAPER_DESIGN_60)
#: The paper's pairs, tangential arms: design 60 has a usable set there (coarse steps).
USABLE = ["--gamma", GAMMA, "--layout", "tangential", "--interference", "paper", "--steps", "16"]


def test_json_has_the_keys_the_issue_names(capsys):
    assert main(["workspace", *USABLE, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    for key in ("usable_volume", "reachable_volume", "components", "box_side", "box_center",
                "cylinder_radius", "cylinder_height", "resolution"):
        assert key in out, key
    assert 0.0 < out["usable_volume"] < out["reachable_volume"]
    assert out["components"] == 1 and len(out["box_center"]) == 3
    assert set(out["bounded_by"]) == {"inv_kJ", "inv_kM"}


def test_table_names_volumes_shapes_and_bounds(capsys):
    assert main(["workspace", *USABLE, "--aspect", "2,2,1"]) == 0
    out = capsys.readouterr().out
    assert "usable " in out and "reachable " in out and "largest box 2:2:1" in out
    assert "largest cylinder" in out and "bounded by" in out and "inv_kJ" in out


def test_a_design_with_no_usable_position_says_why(capsys):
    assert main(["workspace", "--steps", "16"]) == 0  # design 60, every rod pair checked
    out = capsys.readouterr().out
    assert "usable     0 m^3: no usable position on the central column" in out
    assert "rod_clearance" in out


def test_plot_and_html_are_written(tmp_path: Path, capsys):
    png, html = tmp_path / "ws.png", tmp_path / "ws.html"
    assert main(["workspace", *USABLE, "--plot", str(png), "--html", str(html)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "<html" in html.read_text(encoding="utf-8").lower()
    capsys.readouterr()
    # existing files are kept without --force
    assert main(["workspace", *USABLE, "--plot", str(png)]) == 2
    assert "exists; pass --force" in capsys.readouterr().err


def test_tilt_takes_room_away(capsys):
    assert main(["workspace", *USABLE, "--json"]) == 0
    plain = json.loads(capsys.readouterr().out)["usable_volume"]
    assert main(["workspace", *USABLE, "--tilt", "5", "--json"]) == 0
    tilted = json.loads(capsys.readouterr().out)
    assert tilted["orientations"] == 9 and 0.0 < tilted["usable_volume"] < plain


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (["--aspect", "1,0,1"], "side ratios > 0"),
        (["--aspect", "1,1"], "--aspect='1,1': need 3"),
        (["--cylinder-aspect", "0"], "height/diameter must be in [0.001, 1000]"),
        (["--resolution", "0"], "resolution 0 m is outside (0, "),
        (["--resolution", "0.0001"], "over hexa-pin's memory budget of 4 GiB"),
        (["--tilt", "5", "--tilt-steps", "12"], "144 orientations per position, over the cap"),
        (["--steps", "1"], "--steps: 1 must be >= 2"),
        (["--plot", "ws.pdf"], "name a .png or .svg file"),
        (["--tilt", "95"], "outside [0, 90) deg"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(capsys, tmp_path, monkeypatch, argv, fragment):
    monkeypatch.chdir(tmp_path)
    assert main(["workspace", *USABLE, *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and fragment in err, err
