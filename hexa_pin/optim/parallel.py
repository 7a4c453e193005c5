"""Runners that spread a problem's evaluation chunks over processes or a Dask cluster.

A runner is anything with `map(fn, *iterables)` returning results in order; the problem
splits every batch into chunks of a fixed size whatever the runner, so the results are the
same bit for bit with one process, many, or a cluster.
"""

from __future__ import annotations

import ctypes
import multiprocessing
import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import ProcessPoolExecutor
from contextlib import contextmanager, suppress
from typing import Any

from hexa_pin.errors import InvalidInputError, require

#: Seconds to wait for a Dask scheduler before refusing the address.
DASK_CONNECT_TIMEOUT_S = 10
#: Seconds between a worker's checks that its parent still lives (the fallback where the
#: operating system cannot be asked to end it with its parent): an orphan lingers that long.
PARENT_POLL_S = 0.5
#: Seconds terminated workers get to end before they are killed.
STOP_TIMEOUT_S = 5.0
#: prctl(2) option: the signal a process gets when its parent ends (Linux).
_PR_SET_PDEATHSIG = 1


@contextmanager
def process_runner(workers: int) -> Iterator[ProcessPoolExecutor]:
    """Local processes. `spawn`, not `fork`: the parent may have threads (tqdm, BLAS).

    The parent owns interrupts: workers never see Ctrl-C (SIGINT is blocked while they are
    started and ignored in them), and when the block ends by an exception (Ctrl-C, SIGTERM,
    an error) the queued work is cancelled and the workers are terminated at once instead
    of finishing it. A worker whose parent dies, even by kill -9, ends itself.
    """
    ctx = multiprocessing.get_context("spawn")
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=ctx,
                               initializer=_worker_start, initargs=(os.getpid(),))
    try:
        old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
        try:  # each submit starts a worker while none is idle: all of them, now
            for _ in range(workers):
                pool.submit(os.getpid)
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, old)  # a Ctrl-C meanwhile comes now
        yield pool
    except BaseException:
        _stop(pool)
        raise
    pool.shutdown(wait=True)


def _stop(pool: ProcessPoolExecutor) -> None:
    """Cancel what is queued and end the workers now, without waiting for their work."""
    # the pool's own processes: concurrent.futures has no public way to end them before 3.14
    processes = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for proc in processes:
        with suppress(OSError, ValueError):
            proc.terminate()
    deadline = time.monotonic() + STOP_TIMEOUT_S
    for proc in processes:
        with suppress(OSError, ValueError, AssertionError):
            proc.join(max(0.0, deadline - time.monotonic()))
            if proc.is_alive():
                proc.kill()
                proc.join()


def _worker_start(parent: int) -> None:
    """In each worker: Ctrl-C is the parent's to handle; end when the parent ends."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if sys.platform.startswith("linux"):
        with suppress(OSError, AttributeError):
            ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    if os.getppid() != parent:  # it died before the request above was in place
        os._exit(1)
    threading.Thread(target=_watch_parent, args=(parent,), daemon=True,
                     name="hexa-pin-parent-watch").start()


def _watch_parent(parent: int) -> None:
    while os.getppid() == parent:
        time.sleep(PARENT_POLL_S)
    os._exit(1)  # the parent is gone: nobody wants the results


class DaskRunner:
    """`map` through a dask.distributed client; results gathered in order."""

    def __init__(self, client: Any) -> None:
        self.client = client

    def map(self, fn: Callable[..., Any], *iterables: Iterable[Any]) -> list[Any]:
        futures = self.client.map(fn, *iterables, pure=False)
        return list(self.client.gather(futures))


@contextmanager
def dask_runner(address: Any) -> Iterator[DaskRunner]:
    """A runner on the scheduler at `address` (or a `LocalCluster` object)."""
    distributed: Any = require("dask.distributed", "dask", "--dask")
    Client = distributed.Client
    try:
        client = Client(address, timeout=DASK_CONNECT_TIMEOUT_S)
    except (OSError, TimeoutError, ValueError) as exc:
        raise InvalidInputError(f"--dask {address!r}: cannot connect ({exc})") from None
    try:
        yield DaskRunner(client)
    finally:
        client.close()
