"""The static scene opened in headless Chromium, judged from its screenshot's pixels."""

from __future__ import annotations

import io
import shutil
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image  # pillow: a dependency of matplotlib
from selenium import webdriver  # in the [test] extra
from selenium.webdriver.chrome.service import Service

from hexa_pin.cli import main

pytestmark = pytest.mark.browser

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
CHROMEDRIVER = shutil.which("chromedriver")
if CHROMIUM is None or CHROMEDRIVER is None:
    # the one thing the repository cannot install with pip: .ci/run installs it with apt-get
    pytest.skip(
        "headless-browser test skipped: chromium and chromedriver not found on PATH "
        "(.ci/run installs them; Debian: apt-get install chromium chromium-driver)",
        allow_module_level=True,
    )

#: Rod pixels a drawn robot shows at 800x600 (about 1000 are seen); a scene without the
#: robot shows none, so anything between separates the two with a wide margin.
MIN_ROD_PIXELS = 200
#: Seconds to let the viewer build the scene and render; the scene is local, no network.
RENDER_WAIT = 1.5
#: Seconds the sweep has to move the robot on screen: within a second on an idle machine,
#: but software rendering on a loaded one can hold a frame for seconds (0.7 s was too short
#: twice in a full suite), so the test looks again until then.
ANIMATION_DEADLINE_S = 20.0

FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    # WebGL without a GPU: ANGLE on SwiftShader, Chromium's software renderer
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--window-size=800,600",
)


def rod_pixels(png: bytes) -> int:
    """Pixels of the rods' orange (ROD_COLOUR under Lambert shading): R high, G mid, B low."""
    img = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return int(np.sum((r > 150) & (r - g > 60) & (g - b > 20) & (b < 100)))


@pytest.fixture
def browser(tmp_path: Path):
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in (*FLAGS, f"--user-data-dir={tmp_path / 'profile'}"):
        options.add_argument(flag)
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    try:
        yield driver
    finally:
        driver.quit()


def _open(driver, path: Path) -> None:
    driver.get(path.as_uri())
    deadline = time.monotonic() + 10.0
    while not driver.execute_script("return !!document.querySelector('canvas')"):
        assert time.monotonic() < deadline, "the meshcat viewer never created its canvas"
        time.sleep(0.1)
    time.sleep(RENDER_WAIT)


@pytest.mark.slow
def test_static_scene_shows_the_robot(browser, tmp_path: Path) -> None:
    scene = tmp_path / "hexa.html"
    assert main(["view", "--pose", "0.02,-0.01,0.30", "--html", str(scene)]) == 0
    _open(browser, scene)
    png = browser.get_screenshot_as_png()
    (tmp_path / "hexa.png").write_bytes(png)
    assert rod_pixels(png) >= MIN_ROD_PIXELS, f"robot not drawn; screenshot in {tmp_path}"


@pytest.mark.slow
def test_a_scene_without_the_robot_fails_the_pixel_check(browser, tmp_path: Path) -> None:
    # the same viewer page with the robot's objects removed: the check must see the difference
    scene = tmp_path / "hexa.html"
    assert main(["view", "--html", str(scene)]) == 0
    text = scene.read_text()
    start = text.index("var viewer = new MeshCat.Viewer")
    end = text.index("</script>", start)
    blank = tmp_path / "blank.html"
    viewer_only = 'var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));\n'
    blank.write_text(text[:start] + viewer_only + text[end:])
    _open(browser, blank)
    assert rod_pixels(browser.get_screenshot_as_png()) < MIN_ROD_PIXELS / 10


@pytest.mark.slow
def test_sweep_animation_plays_in_the_static_scene(browser, tmp_path: Path) -> None:
    scene = tmp_path / "sweep.html"
    assert main(["view", "--sweep", "workspace", "--html", str(scene)]) == 0
    _open(browser, scene)
    first = browser.get_screenshot_as_png()
    a = np.asarray(Image.open(io.BytesIO(first)).convert("RGB")).astype(int)
    deadline = time.monotonic() + ANIMATION_DEADLINE_S
    while True:
        time.sleep(0.5)
        second = browser.get_screenshot_as_png()
        b = np.asarray(Image.open(io.BytesIO(second)).convert("RGB")).astype(int)
        if np.sum(np.any(a != b, axis=-1)) > 100:
            break
        assert time.monotonic() < deadline, "the robot did not move: no animation"
    assert rod_pixels(first) >= MIN_ROD_PIXELS and rod_pixels(second) >= MIN_ROD_PIXELS
