"""Writing outputs: atomic files, sets of files that appear together, regular files only.

The rules every writer here keeps:

- a reader, or a crash, sees the old file or the new one, never half (temporary file in the
  same folder, fsync, `os.replace`); a failed write leaves no temporary file behind;
- only a regular file is ever replaced. A device, FIFO, socket or folder at an output's path
  is refused, `--force` or not, and so is a symbolic link: replacing the link would break
  the user's layout (the link turns into a file, its target stays stale), and writing
  through it would write somewhere the user did not name;
- no output names a run's or a report's own file in its folder (`OWN_FILES`), `--force` or
  not: the run would no longer load;
- files that belong together (`write_together`) are written in full under temporary names
  and then moved into place, the first-named file last; a crash leaves a note of the set, so
  that a rerun may replace what the crashed one had moved in without `--force`;
- an OSError names the path it happened to (`filename` set), so that the command line can
  print it as one line.
"""

from __future__ import annotations

import json
import math
import os
import stat
import tempfile
from collections.abc import Iterator, Sequence
from contextlib import ExitStack, contextmanager, nullcontext, suppress
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from hexa_pin.errors import InvalidInputError
from hexa_pin.io.locks import FOLDER_LOCK, LOCK_SUFFIX, file_lock_path, hold_lock

#: Temporary files of an atomic write end in this (and start with a dot): ours to remove.
TMP_SUFFIX = ".hexa-pin.tmp"
#: The note of a set of files being moved into place, beside its first file.
SET_SUFFIX = ".hexa-pin-set"

_KINDS = (
    (stat.S_ISDIR, "folder"),
    (stat.S_ISFIFO, "FIFO"),
    (stat.S_ISSOCK, "socket"),
    (stat.S_ISCHR, "character device"),
    (stat.S_ISBLK, "block device"),
)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _named(option: str | None, path: Path) -> str:
    return f"{option} {str(path)!r}" if option else repr(str(path))


def check_replaceable(path: Path, option: str | None = None) -> bool:
    """Whether something is at `path` (a symbolic link counts, dangling or not); raises
    InvalidInputError if it is anything but a regular file (module docstring)."""
    path = Path(path)
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        return False
    if stat.S_ISLNK(st.st_mode):
        target = os.readlink(path)
        raise InvalidInputError(
            f"{_named(option, path)} is a symbolic link (to {target!r}); hexa-pin replaces "
            "only regular files: name the file itself, or another one"
        )
    if not stat.S_ISREG(st.st_mode):
        kind = next((name for test, name in _KINDS if test(st.st_mode)), "special file")
        raise InvalidInputError(
            f"{_named(option, path)} is a {kind}, not a regular file; hexa-pin replaces only "
            "regular files, with --force or not"
        )
    return True


#: Folders whose own files no output may name, `--force` or not: a run folder
#: (`hexa_pin.optim.folder.RUN_FILES`) or a report folder (`hexa_pin.report.reproduce`), which
#: would no longer load. A folder holding any of a group's names is such a folder; a test
#: holds the groups equal to the modules'.
OWN_FILES: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("run", ("run.json", "checkpoint.npz", "history.csv", "pareto.csv", "checkpoint.pkl")),
    ("report", ("REPORT.md", "report.json")),
)


def check_not_owned(path: Path, option: str) -> None:
    """Refuse an output that names one of the own files of the run or report folder it is
    in (`OWN_FILES`): replacing it would break the run, so `--force` does not."""
    path = Path(path)
    for kind, names in OWN_FILES:
        if path.name in names and any(os.path.lexists(path.parent / n) for n in names):
            raise InvalidInputError(
                f"{option} {str(path)!r} is the {kind} folder's own {path.name}; hexa-pin "
                f"never writes an output over a {kind}'s files, --force or not: give another "
                "name")


def check_output_path(path: Path, force: bool, option: str) -> None:
    """Refuse an output with no file name, whose folder is missing, that names a run's own
    file (`check_not_owned`), that is anything but a regular file (`check_replaceable`), or
    that exists without force."""
    path = Path(path)
    if not path.name or path.name in (".", ".."):
        raise InvalidInputError(f"{option} {str(path)!r} has no file name; give one")
    if not path.parent.is_dir():
        folder = str(path.parent)
        raise InvalidInputError(f"{option} {str(path)!r}: folder {folder!r} does not exist")
    check_not_owned(path, option)
    if path.is_dir() and not path.is_symlink():
        raise InvalidInputError(f"{option} {str(path)!r} is a folder; give a file name")
    if check_replaceable(path, option) and not force:
        raise InvalidInputError(f"{option} {str(path)!r} exists; pass --force to overwrite it")


@dataclass(frozen=True)
class Output:
    """One file of a set: where, what, and how the user named it (for messages)."""

    path: Path
    data: bytes
    option: str


def write_output(path: Path, text: str, force: bool, option: str, *,
                 lock: bool = True) -> Path:
    """One user-named text file, checked (`check_output_path`) and written under its lock
    (held by the caller when `lock` is False: `hold_output_locks`)."""
    write_together([Output(Path(path), text.encode("utf-8"), option)], force, lock=lock)
    return Path(path)


def write_together(outputs: Sequence[Output], force: bool, *, lock: bool = True) -> list[Path]:
    """Write files that belong together (module docstring); the paths written.

    Every output is checked first (`check_output_path`; an existing one needs `force`, unless
    a crashed write of this set left it). With `lock`, each output's lock is held
    throughout (`hexa_pin.io.locks`); without, the caller owns their folder.

    Raises:
        InvalidInputError: an output refused, or two outputs naming one file.
        OutputInUseError: another process writes one of them.
        OSError: a write failed (filename set); nothing of the set is left half-written.
    """
    outputs = list(outputs)
    check_distinct([(out.path, out.option) for out in outputs])
    note = _note_path(outputs[0].path)
    with hold_output_locks([(out.path, out.option) for out in outputs]) if lock \
            else nullcontext():
        remove_stale_temps(note.parent, note.name)
        for out in outputs:
            remove_stale_temps(out.path.parent, out.path.name)
        check_together([(out.path, out.option) for out in outputs], force)
        _move_in(outputs, note)
    return [out.path for out in outputs]


def check_distinct(paths: Sequence[tuple[Path, str]]) -> None:
    """Refuse outputs (path, option) that `check_output_path` refuses whatever is there, or
    two of them naming one file."""
    seen: dict[Path, str] = {}
    for path, option in paths:
        check_output_path(Path(path), True, option)
        other = seen.setdefault(Path(path).resolve(), option)
        if other != option:
            raise InvalidInputError(
                f"{option} {str(path)!r} is the same file as the {other} output; "
                "give each output its own name"
            )


@contextmanager
def hold_output_locks(paths: Sequence[tuple[Path, str]]) -> Iterator[None]:
    """Hold the lock of each output (path, option) until the block ends, in one order
    (`hexa_pin.io.locks`), so that a command can own its outputs from its first check to its
    last write; then `write_together(..., lock=False)` writes them. OutputInUseError names
    the holder of one held elsewhere; InvalidInputError as `check_distinct`."""
    check_distinct(paths)
    with ExitStack() as stack:
        for path, option in sorted(paths, key=lambda p: str(Path(p[0]).resolve())):
            stack.enter_context(hold_lock(file_lock_path(Path(path)), _named(option, path)))
        yield


def check_together(paths: Sequence[tuple[Path, str]], force: bool) -> None:
    """Refuse a set of outputs (path, option) as `write_together` would: a path that is not
    a regular file of ours, or exists without `force` (unless a crashed write of this set
    left it). Also before the outputs are made, so that a refusal costs no work; the
    writer checks again under its locks."""
    if not paths:
        return
    left = _read_note(_note_path(Path(paths[0][0])))
    for path, option in paths:
        path = Path(path)
        check_output_path(path, True, option)
        if check_replaceable(path, option) and not force and str(path.resolve()) not in left:
            raise InvalidInputError(f"{option} {str(path)!r} exists; pass --force to overwrite it")


def _move_in(outputs: list[Output], note: Path) -> None:
    temps: list[str] = []
    try:
        for out in outputs:
            temps.append(_write_temp(out.path, out.data))
        if len(outputs) > 1:
            targets = [str(out.path.resolve()) for out in outputs]
            atomic_write_bytes(note, json.dumps({"targets": targets}).encode())
        for out, tmp in reversed(list(zip(outputs, temps, strict=True))):
            _replace(tmp, out.path, out.option)
    finally:
        for tmp in temps:
            Path(tmp).unlink(missing_ok=True)
    note.unlink(missing_ok=True)
    for folder in {out.path.parent for out in outputs}:
        _fsync_folder(folder)


def _note_path(first: Path) -> Path:
    return first.with_name(f".{first.name}{SET_SUFFIX}")


def _read_note(note: Path) -> set[str]:
    from hexa_pin.errors import ModelFileError
    from hexa_pin.io.inputs import MAX_YAML_BYTES, load_json, read_text

    try:
        data = load_json(read_text(note, "set note", MAX_YAML_BYTES), str(note))
        return {str(t) for t in data["targets"]}
    except (OSError, ModelFileError, KeyError, TypeError):  # none, or not one of ours
        return set()


def remove_stale_temps(folder: Path, name: str = "*") -> None:
    """Remove temporary files of ours (of output `name`, or all) in `folder`. Only for an
    owner of those outputs (their lock or their folder's): a live writer's would go too."""
    for tmp in Path(folder).glob(f".{name}.*{TMP_SUFFIX}"):
        with suppress(OSError):
            if stat.S_ISREG(os.lstat(tmp).st_mode):
                tmp.unlink()


def is_ours(name: str) -> bool:
    """Whether a folder entry is a lock, temporary file or set note that hexa-pin makes."""
    return name == FOLDER_LOCK or (
        name.startswith(".") and name.endswith((LOCK_SUFFIX, TMP_SUFFIX, SET_SUFFIX)))


def foreign_entries(folder: Path, allowed: Sequence[str]) -> list[str]:
    """The entries of `folder` that are neither `allowed` names nor `is_ours`, sorted."""
    try:
        names = os.listdir(folder)
    except OSError as exc:
        raise OSError(exc.errno, exc.strerror, str(folder)) from None
    return sorted(n for n in names if n not in allowed and not is_ours(n))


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


def _write_temp(path: Path, data: bytes) -> str:
    """A complete, synced temporary copy of `data` beside `path`; its name."""
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=TMP_SUFFIX)
    except OSError as exc:
        raise OSError(exc.errno, exc.strerror, str(path)) from None
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp, 0o666 & ~_umask())
    except BaseException as exc:
        Path(tmp).unlink(missing_ok=True)
        if isinstance(exc, OSError) and exc.filename is None:  # a write to a file object
            raise OSError(exc.errno, exc.strerror, str(path)) from None
        raise
    return tmp


def _replace(tmp: str, path: Path, option: str | None = None) -> None:
    check_replaceable(path, option)  # again, just before: it may have changed meanwhile
    try:
        os.replace(tmp, path)
    except OSError as exc:
        raise OSError(exc.errno, exc.strerror, str(path)) from None


def _fsync_folder(folder: Path) -> None:
    with suppress(OSError):  # durability only; some file systems refuse a folder's fsync
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def atomic_write_bytes(path: Path | str, data: bytes) -> None:
    """Write through a synced temporary file in the same folder, then `os.replace`.

    The file gets the permissions a plain `open(path, "w")` would give (mkstemp's are 0600).
    Raises InvalidInputError if `path` is anything but a regular file (`check_replaceable`),
    OSError (filename set) if the write fails; the temporary file is removed either way.
    """
    path = Path(path)
    check_replaceable(path)
    tmp = _write_temp(path, data)
    try:
        _replace(tmp, path)
    finally:
        Path(tmp).unlink(missing_ok=True)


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
