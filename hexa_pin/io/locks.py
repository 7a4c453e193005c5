"""One owner per output: an advisory lock held for as long as a command writes there.

A lock is `flock` on a small file beside what it guards (inside a run or report folder, or
beside an output file), holding the owner's process id so that a second process can name
it. The operating system releases a flock however its holder ends, `kill -9` included, so
a lock file left behind by a killed process blocks nobody; the next owner removes it when
it is done.
"""

from __future__ import annotations

import fcntl
import os
from collections.abc import Iterator
from contextlib import contextmanager, suppress
from pathlib import Path

from hexa_pin.errors import OutputInUseError

#: The lock of a folder, inside it.
FOLDER_LOCK = ".hexa-pin.lock"
#: The lock of one output file `name` is `.name` + this, beside it.
LOCK_SUFFIX = ".hexa-pin.lock"


def file_lock_path(path: Path) -> Path:
    """The lock file of output file `path`: `.NAME.hexa-pin.lock` in its folder."""
    path = Path(path)
    return path.with_name(f".{path.name}{LOCK_SUFFIX}")


@contextmanager
def hold_lock(lock_path: Path, what: str) -> Iterator[None]:
    """Own `lock_path` (created if missing) until the block ends.

    Raises:
        OutputInUseError: another process holds it; the message names `what` and the
            holder's process id.
        OSError: the lock file cannot be made (its filename set), e.g. a read-only folder.
    """
    lock_path = Path(lock_path)
    fd = _acquire(lock_path, what)
    try:
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
        yield
    finally:
        # Removed while still held: whoever opened this file meanwhile sees it is no longer
        # the one at the path (`_acquire`) and tries again.
        with suppress(OSError):
            os.unlink(lock_path)
        os.close(fd)


def _acquire(lock_path: Path, what: str) -> int:
    while True:
        fd = os.open(lock_path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = _holder(fd)
            os.close(fd)
            raise OutputInUseError(
                f"{what} is in use by {holder}; wait for it to end or stop it"
            ) from None
        except BaseException:
            os.close(fd)
            raise
        try:
            now = os.stat(lock_path)
        except FileNotFoundError:  # its previous holder removed it after we opened it
            os.close(fd)
            continue
        mine = os.fstat(fd)
        if (now.st_dev, now.st_ino) == (mine.st_dev, mine.st_ino):
            return fd
        os.close(fd)


def _holder(fd: int) -> str:
    try:
        text = os.pread(fd, 32, 0).decode("ascii", errors="replace").strip()
    except OSError:
        text = ""
    if not text.isdigit():  # it has the lock but has not written its id yet
        return "another process"
    return "this process" if int(text) == os.getpid() else f"process {int(text)}"
