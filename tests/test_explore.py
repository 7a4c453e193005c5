"""`hexa-pin explore`: its data against the commands they stand for, the static page, bad input,
and the live server stopped by Ctrl-C with nothing left behind."""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import numpy as np
import pytest

from hexa_pin.cli import main
from hexa_pin.commands.view import sweep_path
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.kinematics import leg_state, rotation_from_rpy_deg
from hexa_pin.indices import evaluate_gammas, local_indices
from hexa_pin.indices.maps import plane_maps
from hexa_pin.viz.explorer import design_panel, live_maps, live_score, open_run

#: The compiled kernel against the numpy reference (1/k, maps): the bar the kernel is held to.
KERNEL_TOL = 1e-10
#: Means over a few poses of numbers in [0, 1], the same formulas on lanes of a batch or
#: alone: a few ulps apart.
ETA_AGREEMENT = 1e-12
#: Seconds for the server to print its URL: imports (meshcat, plotly) and, on a fresh
#: checkout, compiling the kernel.
START_TIMEOUT_S = 600.0
#: Seconds for the server to exit after SIGINT.
STOP_TIMEOUT_S = 60.0


def make_run(out: Path) -> Path:
    """A small real run: grid 2 (8 poses), enough evaluations for a front of a few designs."""
    assert main(["optimize", "--out", str(out), "--evaluations", "3000", "--grid", "2",
                 "--quiet"]) == 0
    return out


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return make_run(tmp_path_factory.mktemp("explore") / "run")


def _explorer(run_dir: Path):
    return open_run(run_dir, lambda lo, hi: sweep_path(lo, hi, 3))


def one_line(capsys: pytest.CaptureFixture[str]) -> str:
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and err.startswith("hexa-pin explore: error:"), err
    return err


def test_panel_numbers_are_the_indices_command(run_dir: Path, capsys) -> None:
    run = _explorer(run_dir)
    assert run.front is not None and len(run.front) >= 2
    k = len(run.front)
    panel = design_panel(run, k)
    capsys.readouterr()
    assert main(["indices", "--from", str(run_dir), "--rank", str(k), "--json"]) == 0
    expected = json.loads(capsys.readouterr().out)
    # every number the panel holds is the command's, to the bit (the command may say more)
    assert {k: expected[k] for k in panel["summary"]} == panel["summary"]
    assert {"eta_J", "eta_M", "margins", "failing"} <= set(panel["summary"])
    assert panel["binding"] in expected["margins"]
    assert len(panel["sweep"]) == len(run.sweep) and panel["sweep"][0] is not None


def test_live_score_is_the_kernel_and_the_reference(run_dir: Path) -> None:
    run = _explorer(run_dir)
    g = run.front.gammas[0]
    pose = [0.01, -0.02, 0.31, 3.0, -2.0, 5.0]
    res = live_score(run, g.tolist(), pose)
    ev = evaluate_gammas(g[None, :], run.settings)
    assert res["eta_J"] == ev.eta_J[0] and res["eta_M"] == ev.eta_M[0]
    # the optimiser scored the front in batches, whose lanes round differently from one design
    assert abs(res["eta_J"] - run.front.eta_J[0]) < ETA_AGREEMENT
    assert abs(res["eta_M"] - run.front.eta_M[0]) < ETA_AGREEMENT
    assert res["feasible"] and res["failing"] == []
    design = run.ranked(1)
    geom = Geometry.of(design)
    R = rotation_from_rpy_deg(pose[3:])
    state = leg_state(geom, np.array([pose[:3]]), R)
    ref = local_indices(geom, state, run.settings)
    assert abs(res["local"]["inv_kJ"] - ref.inv_kJ[0]) < KERNEL_TOL
    assert abs(res["local"]["inv_kM"] - ref.inv_kM[0]) < KERNEL_TOL
    np.testing.assert_allclose(res["joints"]["P"], state.P[0], atol=1e-6)
    maps = plane_maps(design, run.settings)
    got = live_maps(run, g.tolist())["maps"]
    np.testing.assert_allclose(got["inv_kJ"], np.swapaxes(maps.inv_kJ, 1, 2),
                               atol=KERNEL_TOL + 1e-6)  # + the page's six decimals
    np.testing.assert_allclose(got["inv_kM"], np.swapaxes(maps.inv_kM, 1, 2),
                               atol=KERNEL_TOL + 1e-6)


def test_live_score_says_what_fails(run_dir: Path) -> None:
    run = _explorer(run_dir)
    g = run.front.gammas[0].copy()
    bad = g.copy()
    bad[0], bad[1], bad[2] = 0.10, 0.15, 120.0  # r_P sin(θ_P/2) > r_B: no θ_B (eq. 2)
    res = live_score(run, bad.tolist(), [0, 0, 0.3, 0, 0, 0])
    assert "design_error" in res and "theta_B" in res["design_error"].replace("θ_B", "theta_B")
    assert "design_error" in live_maps(run, bad.tolist())
    far = live_score(run, g.tolist(), [0.0, 0.0, 2.0, 0, 0, 0])  # 2 m away: out of reach
    assert far["joints"] is None and "unreachable" in far["pose_error"]
    short = g.copy()
    short[4] = 0.2  # a short rod: something fails over the workspace
    res = live_score(run, short.tolist(), [0, 0, 0.3, 0, 0, 0])
    assert not res["feasible"] and res["failing"] and res["binding"] in res["failing"]
    with pytest.raises(Exception, match="gamma"):
        live_score(run, [1, 2], [0, 0, 0.3, 0, 0, 0])


def _page_data(html: str) -> dict:
    start = html.index('<script type="application/json" id="explorer-data">') + 51
    return json.loads(html[start: html.index("</script>", start)].replace("<\\/", "</"))


@pytest.mark.slow
def test_static_page_holds_every_design_and_no_network(run_dir: Path, tmp_path: Path,
                                                       capsys) -> None:
    out = tmp_path / "front.html"
    assert main(["explore", str(run_dir), "--html", str(out)]) == 0
    html = out.read_text(encoding="utf-8")
    data = _page_data(html)
    n = len(_explorer(run_dir).front)
    assert data["mode"] == "static" and sorted(data["panels"], key=int) == [
        str(k) for k in range(1, n + 1)]
    assert "src=" not in html.replace("data:", "")[:20000] and 'src="http' not in html
    assert "Plotly" in html and "MeshCat" in html
    capsys.readouterr()
    assert main(["explore", str(run_dir), "--html", str(out)]) == 2  # exists, no --force
    assert "--force" in one_line(capsys)


def test_empty_front_page_says_so(run_dir: Path, tmp_path: Path, capsys) -> None:
    empty = tmp_path / "empty"
    empty.mkdir()
    shutil.copy(run_dir / "run.json", empty / "run.json")
    header = (run_dir / "pareto.csv").read_text().splitlines()[0]
    (empty / "pareto.csv").write_text(header + "\n")
    out = tmp_path / "empty.html"
    assert main(["explore", str(empty), "--html", str(out)]) == 0
    assert "holds no designs" in capsys.readouterr().err
    data = _page_data(out.read_text(encoding="utf-8"))
    assert data["front"]["points"] == [] and data["panels"] == {}


def test_bad_input_is_one_line(run_dir: Path, tmp_path: Path, capsys) -> None:
    assert main(["explore", str(tmp_path)]) == 2  # a folder, not a run
    assert "run.json" in one_line(capsys)
    assert main(["explore", str(tmp_path / "missing")]) == 2
    one_line(capsys)
    assert main(["explore", str(run_dir), "--port", "70000"]) == 2
    one_line(capsys)
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        assert main(["explore", str(run_dir), "--port", str(port)]) == 2
        assert "in use" in one_line(capsys)


def _children(pid: int) -> set[int]:
    """Processes whose parent is `pid` (Linux /proc)."""
    out: set[int] = set()
    for task in Path(f"/proc/{pid}/task").iterdir():
        text = (task / "children").read_text().split()
        out.update(int(c) for c in text)
    return out


def start_server(run_dir: Path, *extra: str) -> tuple[subprocess.Popen[str], str]:
    """`hexa-pin explore RUN` as a real process; its URL once it prints it."""
    proc = subprocess.Popen([sys.executable, "-m", "hexa_pin.cli", "explore", str(run_dir),
                             *extra], stdout=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONUNBUFFERED": "1"})
    deadline = time.monotonic() + START_TIMEOUT_S
    assert proc.stdout is not None
    line = proc.stdout.readline()
    assert time.monotonic() < deadline and line.startswith("explore: http://"), line
    return proc, line.split()[1]


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/task").is_dir(), reason="needs Linux /proc")
def test_ctrl_c_stops_the_server_and_leaves_nothing(run_dir: Path) -> None:
    proc, url = start_server(run_dir)
    try:
        assert url.startswith("http://127.0.0.1:")
        page = urllib.request.urlopen(url, timeout=30).read().decode()
        token = _page_data(page)["token"]
        with pytest.raises(urllib.error.HTTPError, match="403"):  # no token: refused
            urllib.request.urlopen(url + "api/design?rank=1", timeout=30)
        ask = urllib.request.Request(url + "api/design?rank=1", headers={"X-Hexa-Token": token})
        assert json.loads(urllib.request.urlopen(ask, timeout=60).read())["rank"] == 1
        children = _children(proc.pid)
        assert children == set(), children  # the server starts no process
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=STOP_TIMEOUT_S) == 130  # interrupted, as every command
        assert proc.stdout is not None and "stopped" in proc.stdout.read()
        with pytest.raises(urllib.error.URLError):
            urllib.request.urlopen(url, timeout=5)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


def test_static_page_with_a_task_shows_the_cycle_time(run_dir: Path, tmp_path: Path) -> None:
    from hexa_pin.cycle.task import load_task
    from hexa_pin.cycle.timing import cycle_time

    task_file = Path(__file__).resolve().parents[1] / "tools" / "tasks" / "paper_cube.yaml"
    out = tmp_path / "cycle.html"
    assert main(["explore", str(run_dir), "--html", str(out), "--task", str(task_file),
                 "--limit", "1"]) == 0
    data = _page_data(out.read_text(encoding="utf-8"))
    assert list(data["panels"]) == ["1"] and len(data["front"]["points"]) == 1
    expected = cycle_time(_explorer(run_dir).ranked(1), load_task(task_file))
    assert data["panels"]["1"]["extras"]["cycle_time_s"] == expected.cycle_time
    assert data["front"]["motion"] == "play the task's cycle"
    # the workspace the design gives, as hexa-pin workspace measures it at the coarse setting
    from hexa_pin.volume import COARSE_STEPS, workspace_volume

    explorer = _explorer(run_dir)
    room = workspace_volume(explorer.ranked(1), explorer.settings, steps=COARSE_STEPS,
                            scan=False)
    assert data["panels"]["1"]["extras"]["usable_volume_m3"] == room.usable_volume > 0.0
    assert data["panels"]["1"]["extras"]["box_side_m"] == room.box_side


def test_a_front_of_other_objectives_is_drawn_in_them_with_the_run_s_task(tmp_path) -> None:
    from helpers import TOOLS

    from hexa_pin.optim import load_pareto
    from hexa_pin.viz.explorer import front_data
    from hexa_pin.viz.explorer_page import front_figure

    out = tmp_path / "fast"
    assert main(["optimize", "--out", str(out), "--objectives", "eta_J,cycle_time", "--task",
                 str(TOOLS / "tasks" / "paper_cube.yaml"), "--evaluations", "300", "--grid", "2",
                 "--interference", "paper", "--quiet"]) == 0
    run = _explorer(out)
    assert run.task is not None and run.task.name and not run.eta_axes  # the run's own task
    data = front_data(run)
    front = load_pareto(out)
    assert data["objectives"] == ["eta_J", "cycle_time"] and data["paper_table2"] is None
    assert [p["xy"] for p in data["points"]] == front.values.tolist()
    assert [p["cycle_time"] for p in data["points"]] == front.value("cycle_time").tolist()
    fig = front_figure(data)
    assert fig["layout"]["yaxis"]["title"]["text"] == "cycle time [s]"
    assert fig["data"][0]["y"] == front.value("cycle_time").tolist()
    panel = design_panel(run, 1)
    assert panel["extras"]["cycle_time_s"] == front.value("cycle_time")[0]
    # a slider's design goes where the optimiser would put it: a front design on its point
    live = live_score(run, front.gammas[0], data["pose_centre"])
    assert abs(live["xy"][0] - front.values[0, 0]) <= ETA_AGREEMENT  # alone, not in a batch
    assert live["xy"][1] == front.values[0, 1]  # the cycle time of one design either way
    assert live_score(run, [0.15, 0.1, 20.0, 0.15, 0.2], data["pose_centre"])["xy"] is None


def test_a_front_whose_axes_leave_out_its_task_still_scores_live(tmp_path) -> None:
    """(η_J, volume, cycle_time): the front is drawn in the first two, without the task."""
    from helpers import TOOLS

    from hexa_pin.optim import load_pareto

    out = tmp_path / "three"
    assert main(["optimize", "--out", str(out), "--objectives", "eta_J,volume,cycle_time",
                 "--task", str(TOOLS / "tasks" / "paper_cube.yaml"), "--evaluations", "200",
                 "--grid", "2", "--interference", "paper", "--quiet"]) == 0
    run = _explorer(out)
    front = load_pareto(out)
    live = live_score(run, front.gammas[0], [0.0, 0.0, 0.3, 0.0, 0.0, 0.0])
    assert abs(live["xy"][0] - front.values[0, 0]) <= ETA_AGREEMENT  # alone, not in a batch
    assert live["xy"][1] == front.values[0, 1]
