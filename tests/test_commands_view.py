"""`hexa-pin view`: static scenes, the server's lifetime, and bad input."""

from __future__ import annotations

import argparse
import contextlib
import json
import os
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from helpers import write_front

import hexa_pin.viz.meshcat_scene as ms
from hexa_pin.cli import main
from hexa_pin.commands.view import sweep_path
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60

#: Homogenising J with the run's length 0.3 m instead of r_P moves design 60's min 1/k_J over
#: the test's box by ~0.07: a change above 0.01 shows the run's length was used.
LENGTH_EFFECT = 0.01
#: Sweep points a + t (b - a) meet the corners to rounding (exactly, as seen); rounding both
#: to 12 decimals, far from any rounding boundary of these coordinates, lets sets match them.
CORNER_DECIMALS = 12
#: A step along an edge is 0.1/15 m up to the rounding of a + t (b - a) (6e-15 relative
#: seen); a jump would be a whole edge or more.
SWEEP_STEP_TOL = 1e-7


@pytest.fixture
def servers(monkeypatch: pytest.MonkeyPatch) -> list:
    """Every meshcat server the command starts, to check that it is gone afterwards."""
    started: list = []
    original = ms.running_visualizer

    @contextlib.contextmanager
    def recording() -> Iterator:
        with original() as server:
            started.append(server)
            yield server

    monkeypatch.setattr(ms, "running_visualizer", recording)
    return started


def _gone(server) -> bool:
    if server.process.poll() is None:
        return False
    try:
        os.kill(server.process.pid, 0)
    except ProcessLookupError:
        return True
    return False


def test_html_scene_is_written_and_the_server_stopped(tmp_path: Path, servers: list) -> None:
    out = tmp_path / "hexa.html"
    assert main(["view", "--pose", "0.02,-0.01,0.30", "--rpy", "3,-2,10", "--html", str(out)]) == 0
    text = out.read_text()
    assert "MeshCat.Viewer" in text and len(text) > 100_000  # viewer inlined: works offline
    assert len(servers) == 1 and _gone(servers[0])
    assert [p.name for p in tmp_path.iterdir()] == ["hexa.html"]  # no temp file left


def test_existing_html_needs_force(tmp_path: Path, servers: list, capsys) -> None:
    out = tmp_path / "hexa.html"
    out.write_text("keep")
    assert main(["view", "--html", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--force" in err[0]
    assert out.read_text() == "keep" and not servers
    assert main(["view", "--html", str(out), "--force", "--color", "inv_kJ"]) == 0
    assert out.read_text() != "keep"
    assert all(_gone(s) for s in servers)


def test_server_mode_prints_the_url_and_stops(servers: list, capsys) -> None:
    assert main(["view", "--sweep", "workspace", "--duration", "0.1"]) == 0
    out = capsys.readouterr().out
    assert "http://" in out
    assert len(servers) == 1 and _gone(servers[0])


def test_ctrl_c_stops_the_server(servers: list, monkeypatch: pytest.MonkeyPatch) -> None:
    import hexa_pin.commands.view as view

    def interrupted(duration: float | None) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(view, "_block", interrupted)
    assert main(["view"]) == 130  # interrupted, as every command
    assert len(servers) == 1 and _gone(servers[0])


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["--pose", "0,0,0.9"], "unreachable"),
        (["--pose", "0,0"], "--pose"),
        (["--html", "/nonexistent-folder/x.html"], "does not exist"),
        (["--from", "RUNDIR", "--rank", "99"], "outside the front"),
        (["--from", "EMPTYDIR", "--rank", "1"], "pareto.csv"),
        (["--rank", "1"], "--from"),
        (["--color", "inv_kJ", "--color-grid", "0"], "--color-grid: 0 must be >= 1"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(
    argv: list[str], needle: str, tmp_path: Path, servers: list, capsys
) -> None:
    run_dir = write_front(tmp_path / "run", [PAPER_DESIGN_60])
    empty = tmp_path / "empty"
    empty.mkdir()
    (empty / "run.json").write_text(json.dumps({"config": {}, "status": "running"}))
    argv = [a.replace("RUNDIR", str(run_dir)).replace("EMPTYDIR", str(empty)) for a in argv]
    assert main(["view", "--duration", "0", *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and needle in err[0], err
    assert all(_gone(s) for s in servers)


def test_design_from_a_run(tmp_path: Path, servers: list) -> None:
    from hexa_pin.commands import _run_design

    run_dir = write_front(tmp_path / "run", [PAPER_DESIGN_60], "tangential",
                          {"settings": {"density": 7800.0}})
    out = tmp_path / "run.html"
    assert main(["view", "--from", str(run_dir), "--rank", "1", "--html", str(out)]) == 0
    assert out.exists()
    # density not given: the run's; the link radius given: it takes precedence
    args = argparse.Namespace(run=str(run_dir), rank=1, gamma=None, layout=None, mode=None,
                              link_radius=0.02, plate_thickness=None, density=None)
    design = _run_design.design_from_run_or_args(args)
    assert design.layout == "tangential" and design.gamma == Design.from_gamma(
        PAPER_DESIGN_60).gamma
    assert (design.density, design.link_radius) == (7800.0, 0.02)


def test_a_run_over_a_box_is_viewed_over_its_box(tmp_path: Path, servers: list, capsys) -> None:
    from hexa_pin.families.hexa.workspace import Workspace
    from hexa_pin.indices import IndexSettings, global_indices, settings_for

    box = ((-0.02, -0.03, 0.27), (0.03, 0.02, 0.32))
    run_dir = write_front(tmp_path / "run", [PAPER_DESIGN_60], "radial",
                          {"settings": {"box": box, "length": 0.3}})
    argv = ["view", "--from", str(run_dir), "--rank", "1", "--color", "inv_kJ",
            "--pose", "0.01,0,0.3", "--html", str(tmp_path / "box.html")]
    assert main(argv) == 0
    shown = capsys.readouterr().out.splitlines()[0].split(": ")[1].split(" .. ")
    design = Design.from_gamma(PAPER_DESIGN_60)
    scored = global_indices(design, Workspace.box(*box, 7), settings_for(design, length=0.3))
    assert [float(v) for v in shown] == [round(scored.min_inv_kJ, 4), round(scored.max_inv_kJ, 4)]
    default = global_indices(design, Workspace.box(*box, 7), IndexSettings())
    assert abs(default.min_inv_kJ - scored.min_inv_kJ) > LENGTH_EFFECT
    path = sweep_path(*(np.array(c) for c in box))
    np.testing.assert_allclose([path.min(axis=0), path.max(axis=0)], box)


def test_sweep_visits_every_corner_of_the_cube() -> None:
    centre = np.array([0.0, 0.0, 0.3])
    path = sweep_path(centre - 0.05, centre + 0.05)
    corners = {tuple(c) for c in np.round(centre + 0.05 * np.array(
        [[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]), CORNER_DECIMALS)}
    assert corners <= {tuple(p) for p in np.round(path, CORNER_DECIMALS)}
    np.testing.assert_allclose(path[0], centre)
    np.testing.assert_allclose(path[-1], centre)
    steps = np.linalg.norm(np.diff(path, axis=0), axis=1)
    assert steps.max() <= 0.1 / 15 * (1 + SWEEP_STEP_TOL)  # no jumps: it moves smoothly


def _children(pid: int) -> list[int]:
    out = []
    for status in Path("/proc").glob("[0-9]*/status"):
        try:
            fields = dict(
                line.split(":\t", 1) for line in status.read_text().splitlines() if ":\t" in line
            )
        except OSError:
            continue
        if int(fields.get("PPid", "0").strip()) == pid:
            out.append(int(status.parent.name))
    return out


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="needs Linux /proc")
@pytest.mark.parametrize(("sig", "status", "word"), [
    ("SIGTERM", 143, "terminated"), ("SIGINT", 130, "interrupted")])
def test_a_signal_stops_the_server_with_its_exit_status(sig: str, status: int,
                                                        word: str) -> None:
    import signal
    import subprocess
    import sys
    import time

    proc = subprocess.Popen(
        [sys.executable, "-m", "hexa_pin.cli", "view"], stdout=subprocess.PIPE,
        stderr=subprocess.PIPE, text=True
    )
    try:
        assert "meshcat: http://" in proc.stdout.readline()
        servers = _children(proc.pid)
        assert len(servers) == 1
        proc.send_signal(getattr(signal, sig))
        assert proc.wait(timeout=30) == status
        assert proc.stderr.read().strip().splitlines()[-1] == f"hexa-pin view: {word}"
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.stdout.close()
        proc.stderr.close()
    deadline = time.monotonic() + 5.0
    while Path(f"/proc/{servers[0]}").exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    alive = Path(f"/proc/{servers[0]}").exists()
    if alive:  # don't leave it behind when the test fails
        os.kill(servers[0], signal.SIGKILL)
    assert not alive, "meshcat server left running"


def test_a_tilted_run_colours_each_point_by_its_worst_orientation(
    tmp_path: Path, servers: list, capsys
) -> None:
    from hexa_pin.families.hexa.workspace import Workspace
    from hexa_pin.indices import position_indices, settings_for

    run_dir = write_front(tmp_path / "run", [PAPER_DESIGN_60], "radial",
                          {"settings": {"max_tilt_deg": 6.0, "tilt_steps": 3}})
    argv = ["view", "--from", str(run_dir), "--rank", "1", "--color", "inv_kM",
            "--color-grid", "5", "--html", str(tmp_path / "tilted.html")]
    assert main(argv) == 0
    first = capsys.readouterr().out.splitlines()[0]
    assert "worst over 9 orientations (tilts up to 6 deg)" in first
    design = Design.from_gamma(PAPER_DESIGN_60)
    settings = settings_for(design, max_tilt_deg=6.0, tilt_steps=3)
    grid = Workspace.box(*settings.workspace().bounds, 5).positions
    _, worst = position_indices(design, grid, settings)
    assert [float(v) for v in first.split(": ")[1].split(" .. ")] == [
        round(float(worst.min()), 4), round(float(worst.max()), 4)]
