"""`hexa-pin cycle`: the table, --json, --plot, and bad input as one line with exit 2."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from hexa_pin.cli import main
from hexa_pin.cycle.task import SHIPPED_TASKS_DIR as TASKS

CUBE = str(TASKS / "paper_cube.yaml")
GAMMA = "--gamma=0.1912,0.1498,119.9891,0.25,0.4162"


def test_json(capsys):
    assert main(["cycle", GAMMA, "--task", CUBE, "--grid", "30", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["cycle_time"] > 0 and out["picks_per_minute"] == pytest.approx(
        60 / out["cycle_time"])
    assert len(out["peak_torque_Nm"]) == len(out["rms_torque_Nm"]) == 6
    assert len(out["peak_speed_rad_s"]) == 6 and out["binding"]
    assert {"limit", "motors", "s0_m", "s1_m", "t0_s", "t1_s"} <= set(out["binding"][0])
    assert out["grid"] == 30


def test_table_and_plot(tmp_path, capsys):
    plot = tmp_path / "cycle.png"
    assert main(["cycle", "--task", CUBE, "--grid", "30", "--plot", str(plot)]) == 0
    text = capsys.readouterr().out
    assert "picks/min" in text and "binding limits" in text and "peak torque" in text
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert main(["cycle", "--task", CUBE, "--grid", "30", "--plot", str(plot)]) == 2
    assert "exists; pass --force" in capsys.readouterr().err


def test_the_figure_draws_limits_and_binding(tmp_path):
    from hexa_pin.cycle.task import load_task
    from hexa_pin.cycle.timing import cycle_time
    from hexa_pin.families.hexa.design import Design
    from hexa_pin.families.hexa.paper import PAPER_DESIGN_60
    from hexa_pin.viz.cycle_plot import cycle_figure, plotted

    task = load_task(CUBE)
    result = cycle_time(Design.from_gamma(PAPER_DESIGN_60), task, grid=30)
    fig = cycle_figure(result, task)
    assert plotted(fig, "torque_limit") == 2 and plotted(fig, "speed_limit") == 2
    assert sum(plotted(fig, f"torque_{i}") for i in range(1, 7)) == 6
    assert plotted(fig, "binding") == 3 * len(result.segments)


def _error(capsys) -> str:
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    return err


def test_bad_task_files(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    for text, words in (
        ("path: [unclosed", "not valid YAML"),
        ("motor: {peak_torque_Nm: 1, max_speed_rad_s: 1}\n", "missing key 'path'"),
        (Path(CUBE).read_text() + "speed: 3\n", "unknown key 'speed'"),
        (Path(CUBE).read_text().replace("peak_torque_Nm: 38.2", "peak_torque_Nm: -1"),
         "motor.peak_torque_Nm=-1 N m is outside (0, "),
    ):
        bad.write_text(text)
        assert main(["cycle", "--task", str(bad)]) == 2
        assert words in _error(capsys)
    assert main(["cycle", "--task", str(tmp_path / "none.yaml")]) == 2
    assert "cannot read task file" in _error(capsys)


def test_design_that_cannot_do_the_cycle(tmp_path, capsys):
    far = tmp_path / "far.yaml"
    far.write_text(Path(CUBE).read_text().replace("0.04575, 0.0", "0.94575, 0.0"))
    assert main(["cycle", "--task", str(far), "--grid", "10"]) == 2
    assert "cannot do the cycle" in _error(capsys)
    weak = tmp_path / "weak.yaml"
    weak.write_text(Path(CUBE).read_text().replace("peak_torque_Nm: 38.2", "peak_torque_Nm: 1"))
    assert main(["cycle", "--task", str(weak), "--grid", "10"]) == 2
    assert "gravity alone needs" in _error(capsys)
    assert main(["cycle", "--task", CUBE, "--grid", "1"]) == 2
    assert "must be >= 2" in _error(capsys)
    assert main(["cycle", "--task", CUBE, "--grid", "10000000"]) == 2
    assert "is outside [2, 20000]" in _error(capsys)


def test_shipped_tasks_by_name_and_listed_in_help(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # by name from any folder
    assert main(["cycle", GAMMA, "--task", "paper_cube", "--grid", "30", "--json"]) == 0
    by_name = json.loads(capsys.readouterr().out)
    assert main(["cycle", GAMMA, "--task", CUBE, "--grid", "30", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["cycle_time"] == by_name["cycle_time"]
    for command in ("cycle", "optimize"):
        assert main([command, "--help"]) == 0
        assert "(paper_cube, standard" in " ".join(capsys.readouterr().out.split())
    assert main(["cycle"]) == 2
    assert "give --task NAME or FILE (shipped: paper_cube, standard)" in _error(capsys)
