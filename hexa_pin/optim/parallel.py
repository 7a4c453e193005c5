"""Runners that spread a problem's evaluation chunks over processes or a Dask cluster.

A runner is anything with `map(fn, *iterables)` returning results in order; the problem
splits every batch into chunks of a fixed size whatever the runner, so the results are the
same bit for bit with one process, many, or a cluster.
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import ProcessPoolExecutor
from contextlib import contextmanager
from typing import Any

from hexa_pin.errors import InvalidInputError, require

#: Seconds to wait for a Dask scheduler before refusing the address.
DASK_CONNECT_TIMEOUT_S = 10


@contextmanager
def process_runner(workers: int) -> Iterator[ProcessPoolExecutor]:
    """Local processes. `spawn`, not `fork`: the parent may have threads (tqdm, BLAS)."""
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
        yield pool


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
