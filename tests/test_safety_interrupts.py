"""Ctrl-C and SIGTERM end `optimize --workers 2` within seconds: one line, exit 130 / 143,
the checkpoint intact, no process left; the workers of a parent killed with -9 end too."""

from __future__ import annotations

import os
import signal
import subprocess
from pathlib import Path

import pytest
from safety_util import END_TIMEOUT_S, cli, kill_session, session_members, wait_for, wait_gone

from hexa_pin.optim.folder import CHECKPOINT_FILE, load_checkpoint, load_config

#: Long enough to be running when it is stopped (it is always stopped).
LONG = ["--evaluations", "5000000", "--grid", "3", "--quiet", "--workers", "2"]


def _running(out: Path) -> subprocess.Popen:
    proc = cli(["optimize", "--out", str(out), *LONG])
    wait_for(lambda: (out / CHECKPOINT_FILE).exists(), proc, what="the first checkpoint")
    wait_for(lambda: len(session_members(proc.pid)) >= 3, proc, what="two workers")
    return proc


@pytest.mark.slow
@pytest.mark.parametrize(("sig", "status", "word"),
                         [(signal.SIGINT, 130, "interrupted"), (signal.SIGTERM, 143, "terminated")])
def test_an_interrupt_ends_a_run_with_workers_in_one_line(sig, status, word, tmp_path) -> None:
    out = tmp_path / "run"
    proc = _running(out)
    try:
        if sig == signal.SIGINT:  # Ctrl-C: the terminal signals the whole foreground group
            os.killpg(proc.pid, sig)
        else:  # kill, timeout(1): the parent alone
            proc.send_signal(sig)
        code = proc.wait(timeout=END_TIMEOUT_S)
        left = wait_gone(proc.pid)
    finally:
        kill_session(proc.pid)
        proc.kill()
        proc.wait()
    err = proc.stderr.read().decode().strip() if proc.stderr else ""
    assert code == status, err
    assert err.count("\n") == 0 and err.startswith(f"hexa-pin optimize: {word};"), err
    assert "--resume" in err
    assert left == [], f"processes left: {left}"
    load_checkpoint(out / CHECKPOINT_FILE, load_config(out).digest())  # intact


@pytest.mark.slow
def test_the_workers_of_a_killed_parent_end(tmp_path) -> None:
    out = tmp_path / "run"
    proc = _running(out)
    workers = [pid for pid in session_members(proc.pid) if pid != proc.pid]
    try:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        left = wait_gone(proc.pid)
    finally:
        kill_session(proc.pid)
    assert workers and left == [], f"of {workers}, left: {left}"
