"""Helpers of the tests/test_safety_*.py files: real processes, locks, one-line errors."""

from __future__ import annotations

import fcntl
import os
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest

from hexa_pin.cli import main

#: Seconds a started hexa-pin process may take to reach a state the test waits for (imports,
#: the kernel's JIT cache, spawning workers), on a loaded 2-core machine.
START_TIMEOUT_S = 180.0
#: Seconds an interrupted or orphaned process may take to be gone.
END_TIMEOUT_S = 60.0

#: A tiny real run: 8 poses per design.
TINY = ["--grid", "2", "--quiet"]
#: The paper's Bees (Table 1): 150 scouts, then 2180 evaluations, enough for a front at grid 2.
TABLE1 = ["--algorithm", "bees"]


def one_line_error(capsys: pytest.CaptureFixture[str], command: str) -> str:
    """The captured stderr, asserted to be one error line of `hexa-pin COMMAND`."""
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and err.startswith(f"hexa-pin {command}: error:"), err
    return err


def cli(args: list[str], **popen: object) -> subprocess.Popen:
    """`python -m hexa_pin.cli ARGS` in a new session (its own process group)."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    popen.setdefault("stdout", subprocess.DEVNULL)
    popen.setdefault("stderr", subprocess.PIPE)
    return subprocess.Popen([sys.executable, "-m", "hexa_pin.cli", *args], env=env,
                            start_new_session=True, **popen)  # type: ignore[call-overload]


def wait_for(ready: Callable[[], bool], proc: subprocess.Popen | None = None,
             timeout: float = START_TIMEOUT_S, what: str = "") -> None:
    deadline = time.monotonic() + timeout
    while not ready():
        if proc is not None and proc.poll() is not None:
            err = proc.stderr.read().decode() if proc.stderr else ""
            raise AssertionError(f"the process ended before {what}: {err}")
        assert time.monotonic() < deadline, f"timed out waiting for {what}"
        time.sleep(0.01)


def session_members(sid: int) -> list[int]:
    """Live processes of session `sid` (from /proc; zombies left out)."""
    found = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            text = Path(f"/proc/{entry}/stat").read_text()
        except OSError:
            continue
        fields = text[text.rindex(")") + 2 :].split()  # after "pid (comm) "
        state, session = fields[0], int(fields[3])
        if session == sid and state != "Z":
            found.append(int(entry))
    return found


def wait_gone(sid: int, timeout: float = END_TIMEOUT_S) -> list[int]:
    """Wait until no process of session `sid` is left; those left at the deadline."""
    deadline = time.monotonic() + timeout
    while (left := session_members(sid)) and time.monotonic() < deadline:
        time.sleep(0.05)
    return left


def kill_session(sid: int) -> None:
    for pid in session_members(sid):
        try:
            os.kill(pid, 9)
        except ProcessLookupError:
            pass


@contextmanager
def held_lock(lock_path: Path, pid: int = 4242) -> Iterator[None]:
    """Hold `lock_path` as another hexa-pin process would, claiming to be process `pid`."""
    fd = os.open(lock_path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        os.ftruncate(fd, 0)
        os.write(fd, f"{pid}\n".encode())
        yield
    finally:
        os.close(fd)


def tiny_run(out: Path, *extra: str) -> Path:
    """A finished real run into `out` (2330 evaluations of 8 poses each)."""
    assert main(["optimize", "--out", str(out), "--evaluations", "300", *TABLE1, *TINY,
                 *extra]) == 0
    return out


def leftovers(folder: Path) -> list[str]:
    """Temporary files, set notes and lock files of ours left in `folder`."""
    return sorted(p.name for p in folder.iterdir()
                  if p.name.endswith((".tmp", ".hexa-pin-set", ".lock")))


#: Address space a test that reproduces an over-budget request may add to its process
#: [bytes]: a refusal allocates nothing; a regression then fails with MemoryError instead of
#: growing until the kernel kills the machine's processes.
CAPPED_HEADROOM_BYTES = 2 * 2**30


@contextmanager
def memory_capped(headroom: int = CAPPED_HEADROOM_BYTES) -> Iterator[None]:
    """Lower this process's RLIMIT_AS to its current size + `headroom` for the block."""
    import resource

    with open("/proc/self/status", encoding="ascii") as status:
        size_kb = next(int(line.split()[1]) for line in status if line.startswith("VmSize:"))
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    cap = size_kb * 1024 + headroom
    resource.setrlimit(resource.RLIMIT_AS, (cap if hard < 0 else min(cap, hard), hard))
    try:
        yield
    finally:
        resource.setrlimit(resource.RLIMIT_AS, (soft, hard))
