"""The design explorer used as a user would, in headless Chromium: click a design of the front,
move sliders, export a package; the static page opened with the network off."""

from __future__ import annotations

import io
import json
import signal
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from selenium import webdriver
from test_browser import CHROMEDRIVER, CHROMIUM, FLAGS, rod_pixels
from test_explore import STOP_TIMEOUT_S, make_run, start_server

from hexa_pin.cli import main
from hexa_pin.commands.view import sweep_path
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.kinematics import leg_state
from hexa_pin.families.hexa.model.package import PACKAGE_FILES
from hexa_pin.indices import evaluate_gammas, local_indices
from hexa_pin.io.package_files import MANIFEST
from hexa_pin.viz.explorer import open_run

pytestmark = pytest.mark.browser

WINDOW = "--window-size=1400,1100"
#: Seconds for a page to load its scripts and data, or for an update to show.
WAIT_S = 60.0
#: Seconds to let meshcat render after a change (software WebGL).
RENDER_WAIT = 1.5
#: Scene pixels that must change when another design is shown (the pane is 660 x 420; a
#: different design moves hundreds of link pixels, rendering noise moves none).
MIN_CHANGED_PIXELS = 300
#: Rod pixels the static page's scene shows with the robot drawn (about 1500 are seen); an
#: empty scene shows none.
MIN_ROD_PIXELS = 200
#: The kernel's 1/k against the numpy reference.
KERNEL_TOL = 1e-10
SCORE_KEYS = ("eta_J", "eta_M", "min_inv_kJ", "max_inv_kJ", "min_inv_kM", "max_inv_kM")


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return make_run(tmp_path_factory.mktemp("browse") / "run")


@pytest.fixture(scope="module")
def browser(tmp_path_factory: pytest.TempPathFactory):
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    profile = tmp_path_factory.mktemp("profile")
    flags = [f for f in FLAGS if not f.startswith("--window-size")]
    for flag in (*flags, WINDOW, "--no-first-run", f"--user-data-dir={profile}"):
        options.add_argument(flag)
    from selenium.webdriver.chrome.service import Service

    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    try:
        yield driver
    finally:
        driver.quit()


@pytest.fixture(scope="module")
def exports(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The folder the server's page exports under (--export-dir)."""
    return tmp_path_factory.mktemp("exports")


@pytest.fixture(scope="module")
def server(run_dir: Path, exports: Path):
    proc, url = start_server(run_dir, "--export-dir", str(exports))
    try:
        yield url
    finally:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=STOP_TIMEOUT_S)
        finally:
            if proc.poll() is None:
                proc.kill()


def wait_for(driver, script: str, what: str, timeout: float = WAIT_S):
    deadline = time.monotonic() + timeout
    while True:
        value = driver.execute_script("return " + script)
        if value:
            return value
        assert time.monotonic() < deadline, f"timed out waiting for {what}"
        time.sleep(0.1)


def scene_png(driver) -> np.ndarray:
    time.sleep(RENDER_WAIT)
    png = driver.find_element("id", "scene").screenshot_as_png
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)


def changed(a: np.ndarray, b: np.ndarray) -> int:
    return int(np.sum(np.any(np.abs(a - b) > 40, axis=-1)))


def shown(driver) -> dict[str, float]:
    """Every number the scores and margins tables show, in full (their data-value)."""
    cells = driver.execute_script(
        "return [...document.querySelectorAll('[data-key]')].map(e => [e.dataset.key, "
        "e.dataset.value])")
    return {k: float(v) for k, v in cells}


def click_design(driver, rank: int) -> None:
    """Click the front's point of design `rank` where plotly drew it."""
    from selenium.webdriver.common.action_chains import ActionChains

    dx, dy = driver.execute_script("""
        const gd = document.getElementById('front'), fl = gd._fullLayout;
        const t = gd.data.find(d => d.meta === 'front');
        const i = t.customdata.findIndex(c => c[0] === arguments[0]);
        const r = gd.getBoundingClientRect();
        return [fl.xaxis._offset + fl.xaxis.l2p(t.x[i]) - r.width / 2,
                fl.yaxis._offset + fl.yaxis.l2p(t.y[i]) - r.height / 2];""", rank)
    front = driver.find_element("id", "front")
    ActionChains(driver).move_to_element_with_offset(front, int(dx), int(dy)).click().perform()
    wait_for(driver, f"window.hexaExplorer.rank === {rank}", f"design {rank} to show")


def indices_json(run_dir: Path, rank: int, capsys) -> dict:
    capsys.readouterr()
    assert main(["indices", "--from", str(run_dir), "--rank", str(rank), "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def check_numbers(driver, run_dir: Path, rank: int, capsys) -> None:
    expected = indices_json(run_dir, rank, capsys)
    numbers = shown(driver)
    for key in SCORE_KEYS:
        assert numbers[key] == expected[key], key
    for key, value in expected["margins"].items():
        assert numbers[f"margin:{key}"] == value, key


def press(driver, name: str, key: str, times: int = 1) -> None:
    """Keys on slider `name`, as a user's keyboard would move it; waits for the update."""
    before = driver.execute_script("return window.hexaExplorer.updates")
    slider = driver.find_element("css selector", f"input[data-name='{name}']")
    for _ in range(times):
        slider.send_keys(key)
    wait_for(driver, f"window.hexaExplorer.updates > {before} && !window.hexaExplorer.inflight",
             f"the {name} slider's update")


@pytest.mark.slow
def test_live_page_click_slide_export(browser, server, run_dir: Path, exports: Path,
                                      capsys) -> None:
    from selenium.webdriver.common.keys import Keys

    browser.get(server)
    wait_for(browser, "window.hexaExplorer && window.hexaExplorer.rank === 1", "the page")
    first = scene_png(browser)
    run = open_run(run_dir, lambda lo, hi: sweep_path(lo, hi, 3))
    k = len(run.front)
    click_design(browser, k)
    other = scene_png(browser)
    assert changed(first, other) > MIN_CHANGED_PIXELS
    check_numbers(browser, run_dir, k, capsys)

    press(browser, "l2", Keys.ARROW_RIGHT, 3)  # γ: re-scored on the kernel
    gamma = browser.execute_script("return window.hexaExplorer.gamma")
    assert gamma[4] > run.front.gammas[k - 1][4]
    ev = evaluate_gammas(np.array([gamma]), run.settings)
    numbers = shown(browser)
    assert numbers["eta_J"] == ev.eta_J[0] and numbers["eta_M"] == ev.eta_M[0]
    assert numbers["eta_J"] != run.front.eta_J[k - 1]
    for key, value in zip(ev.constraint_names, ev.margins[0], strict=True):
        assert numbers[f"margin:{key}"] == value, key

    press(browser, "x", Keys.END)  # the pose: the platform moves to the box's edge
    moved = scene_png(browser)
    assert changed(other, moved) > MIN_CHANGED_PIXELS
    pose = browser.execute_script("return window.hexaExplorer.pose")
    design = run.design(gamma)
    geom = Geometry.of(design)
    state = leg_state(geom, np.array([pose[:3]]))
    ref = local_indices(geom, state, run.settings)
    assert abs(shown(browser)["pose_inv_kJ"] - ref.inv_kJ[0]) < KERNEL_TOL
    wait_for(browser, "window.hexaExplorer.followed > 0", "the maps to follow")
    latencies = browser.execute_script("return window.hexaExplorer.latencies")
    print(f"\nslider move -> robot, scores and margins redrawn: {latencies} ms "
          f"(median {np.median(latencies):.0f} ms)")

    folder = exports / "hexa_slider_description"
    field = browser.find_element("id", "export-dir")
    field.clear()
    field.send_keys(str(folder))
    browser.find_element("id", "export-button").click()
    wait_for(browser, "document.getElementById('export-result').dataset.ok", "the export")
    assert browser.find_element("id", "export-result").get_attribute("data-ok") == "true"
    files = sorted(p.relative_to(folder).as_posix() for p in folder.rglob("*") if p.is_file())
    assert files == sorted([*PACKAGE_FILES, MANIFEST])
    assert f"{gamma[4]:.10g}" in (folder / "README.md").read_text()


@pytest.mark.slow
def test_static_page_offline(browser, run_dir: Path, tmp_path: Path, capsys) -> None:
    page = tmp_path / "front.html"
    assert main(["explore", str(run_dir), "--html", str(page)]) == 0
    browser.set_network_conditions(offline=True, latency=0, download_throughput=0,
                                   upload_throughput=0)
    try:
        browser.get(page.as_uri())
        wait_for(browser, "window.hexaExplorer && window.hexaExplorer.rank === 1", "the page")
        n = len(open_run(run_dir, lambda lo, hi: sweep_path(lo, hi, 3)).front)
        points = browser.execute_script(
            "return document.querySelectorAll('#front .scatterlayer .trace:first-child "
            ".point').length")
        assert points == n
        first = scene_png(browser)
        pixels = rod_pixels(browser.find_element("id", "scene").screenshot_as_png)
        assert pixels > MIN_ROD_PIXELS, pixels
        click_design(browser, n)
        assert changed(first, scene_png(browser)) > MIN_CHANGED_PIXELS
        check_numbers(browser, run_dir, n, capsys)
        assert browser.find_element("css selector", "input[data-name='l1']").get_attribute(
            "disabled")  # the sliders need the live page
    finally:
        browser.delete_network_conditions()


@pytest.mark.slow
def test_static_page_of_a_cycle_time_front_marks_the_chosen_design_on_its_axes(
        browser, tmp_path: Path) -> None:
    from helpers import TOOLS

    from hexa_pin.optim import load_pareto

    run = tmp_path / "fast"
    assert main(["optimize", "--out", str(run), "--objectives", "eta_J,cycle_time", "--task",
                 str(TOOLS / "tasks" / "paper_cube.yaml"), "--evaluations", "300", "--grid",
                 "2", "--interference", "paper", "--quiet"]) == 0
    front = load_pareto(run)
    page = tmp_path / "fast.html"
    assert main(["explore", str(run), "--html", str(page), "--limit", "3"]) == 0
    browser.get(page.as_uri())
    wait_for(browser, "window.hexaExplorer && window.hexaExplorer.rank === 1", "the page")
    k = min(3, len(front))
    click_design(browser, k)
    marked = browser.execute_script("""
        const t = document.getElementById('front').data.find(d => d.meta === 'selected');
        return [t.x[0], t.y[0]];""")
    assert marked == front.values[k - 1].tolist()  # where pareto.csv puts it, not at (η_J, η_M)
    assert shown(browser)["cycle_time_s"] == front.value("cycle_time")[k - 1]
