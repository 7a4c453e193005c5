"""Atomic file writes: a reader, or a crash, sees the old file or the new one, never half."""

from __future__ import annotations

import math
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from hexa_pin.errors import InvalidInputError


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def check_output_path(path: Path, force: bool, option: str) -> None:
    """Refuse an output whose folder is missing, that is a folder, or exists without force."""
    path = Path(path)
    if not path.name or path.name in (".", ".."):
        raise InvalidInputError(f"{option} {str(path)!r} has no file name; give one")
    if not path.parent.is_dir():
        folder = str(path.parent)
        raise InvalidInputError(f"{option} {str(path)!r}: folder {folder!r} does not exist")
    if path.is_dir():
        raise InvalidInputError(f"{option} {str(path)!r} is a folder; give a file name")
    if path.exists() and not force:
        raise InvalidInputError(f"{option} {str(path)!r} exists; pass --force to overwrite it")


def write_output(path: Path, text: str, force: bool, option: str) -> Path:
    """`atomic_write_text` of a user-named output, checked first (`check_output_path`); a
    failing write is one InvalidInputError naming the option, the path and the reason."""
    path = Path(path)
    check_output_path(path, force, option)
    try:
        atomic_write_text(path, text)
    except OSError as exc:
        raise InvalidInputError(f"{option} {str(path)!r}: cannot write ({exc.strerror})") from None
    return path


def output_folder(path: Path, option: str) -> Path:
    """Create a user-named output folder (and its parents) if missing; a file in the way or a
    folder that cannot be made is one InvalidInputError naming the option and the reason."""
    path = Path(path)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        where = exc.filename or path
        raise InvalidInputError(
            f"{option} {str(path)!r}: cannot make the folder {str(where)!r} ({exc.strerror})"
        ) from None
    return path


def atomic_write_bytes(path: Path | str, data: bytes) -> None:
    """Write through a temporary file in the same folder, fsync, then `os.replace`.

    The file gets the permissions a plain `open(path, "w")` would give (mkstemp's are 0600).
    """
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def atomic_write_text(path: Path | str, text: str) -> None:
    """`atomic_write_bytes` of UTF-8 text."""
    atomic_write_bytes(path, text.encode("utf-8"))


def jsonable(value: Any) -> Any:
    """`value` with numpy types and non-finite floats (as None) made JSON-ready."""
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return jsonable(value.tolist())
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, float | np.floating):
        f = float(value)
        return f if math.isfinite(f) else None
    return value
