"""The design explorer's screenshot and its slider latency, measured in headless Chromium.

    python tools/explore_screenshot.py RUN tools/figures/explore.png [--rank K] [--moves N]

Starts `hexa-pin explore RUN` (a real process), opens it in headless Chromium (Debian's
chromium and chromedriver), clicks design K of the front where plotly drew it, moves the
l2 slider N times by one step and the x slider N times, and prints how long each move took
from the key press to the frame that shows the re-scored robot, scores and margins (the
page's own measure, `window.hexaExplorer.latencies`) and the server's share. Then writes a
screenshot of the whole page. Stops the server with SIGINT.
"""

from __future__ import annotations

import argparse
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run",
         "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--window-size=1400,1250")


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run", type=Path, help="a run folder (optimize --out)")
    p.add_argument("out", type=Path, help="PNG to write")
    p.add_argument("--rank", type=int, default=None,
                   help="design clicked (default: the middle of the front)")
    p.add_argument("--moves", type=int, default=10, help="moves of each slider (default 10)")
    args = p.parse_args()
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.keys import Keys

    proc = subprocess.Popen([sys.executable, "-m", "hexa_pin.cli", "explore", str(args.run)],
                            stdout=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONUNBUFFERED": "1"})
    profile = tempfile.mkdtemp(prefix="explore-shot-")
    driver = None
    try:
        assert proc.stdout is not None
        url = proc.stdout.readline().split()[1]
        options = webdriver.ChromeOptions()
        options.binary_location = shutil.which("chromium") or "/usr/bin/chromium"
        for flag in (*FLAGS, f"--user-data-dir={profile}"):
            options.add_argument(flag)
        driver = webdriver.Chrome(service=Service(shutil.which("chromedriver")), options=options)
        driver.get(url)

        def wait(script: str) -> None:
            deadline = time.monotonic() + 120.0
            while not driver.execute_script("return " + script):
                if time.monotonic() > deadline:
                    raise SystemExit(f"timed out: {script}")
                time.sleep(0.05)

        wait("window.hexaExplorer && window.hexaExplorer.rank === 1")
        n = driver.execute_script("return document.getElementById('front').data[0].x.length")
        rank = args.rank or (n + 1) // 2
        dx, dy = driver.execute_script("""
            const gd = document.getElementById('front'), fl = gd._fullLayout, t = gd.data[0];
            const i = t.customdata.findIndex(c => c[0] === arguments[0]);
            const r = gd.getBoundingClientRect();
            return [fl.xaxis._offset + fl.xaxis.l2p(t.x[i]) - r.width / 2,
                    fl.yaxis._offset + fl.yaxis.l2p(t.y[i]) - r.height / 2];""", rank)
        front = driver.find_element("id", "front")
        ActionChains(driver).move_to_element_with_offset(front, int(dx), int(dy)).click().perform()
        wait(f"window.hexaExplorer.rank === {rank}")
        server_ms = []
        for name in ("l2", "x"):
            slider = driver.find_element("css selector", f"input[data-name='{name}']")
            for _ in range(args.moves):
                before = driver.execute_script("return window.hexaExplorer.latencies.length")
                slider.send_keys(Keys.ARROW_RIGHT)
                wait(f"window.hexaExplorer.latencies.length > {before} && "
                     "!window.hexaExplorer.inflight")
                server_ms.append(driver.execute_script("return window.hexaExplorer.lastServerMs"))
        wait("window.hexaExplorer.followed > 0")
        time.sleep(2.0)
        lat = np.array(driver.execute_script("return window.hexaExplorer.latencies"))
        print(f"{len(lat)} slider moves (design {rank} of {n}): move -> robot, scores and "
              f"margins redrawn: median {np.median(lat):.0f} ms, max {np.max(lat):.0f} ms; "
              f"server re-score median {np.median(server_ms):.0f} ms")
        height = driver.execute_script("return document.body.scrollHeight")
        driver.set_window_size(1400, height + 20)
        time.sleep(2.0)
        args.out.parent.mkdir(parents=True, exist_ok=True)
        driver.save_screenshot(str(args.out))
        print(f"wrote {args.out}")
    finally:
        if driver is not None:
            driver.quit()
        proc.send_signal(signal.SIGINT)
        proc.wait(timeout=60)
        shutil.rmtree(profile, ignore_errors=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
