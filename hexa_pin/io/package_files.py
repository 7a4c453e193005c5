"""Writing a description package's files: one owner at a time, and only files of ours.

hexa-pin keeps a note of every package it writes, `MANIFEST` inside it: the files it wrote
there. `--force` replaces exactly the files of that list and deletes nothing: a file of the
user's (anything the manifest does not list: a note, an empty folder, their own
`urdf/hexa.urdf`) is kept, or, where the package would write over it, refused, `--force` or
not; a folder without our manifest holds no file of ours. The manifest is written before
the files, listing what is there already and what comes, so that a crash leaves every file
of ours on the list.

The files are written as one set (`hexa_pin.io.files.write_together`): a reader sees all the old
ones or all the new. The package's lock, `.DIR.hexa-pin.lock` beside the folder
(`hexa_pin.io.locks`), is held by the caller from its first check to its last write
(`package_lock`), so a second export into the same folder is refused naming the first.
"""

from __future__ import annotations

import json
import os
import stat
from collections.abc import Iterator, Sequence
from contextlib import contextmanager, nullcontext, suppress
from pathlib import Path, PurePosixPath

from hexa_pin.errors import InvalidInputError
from hexa_pin.io.files import (
    OWN_FILES,
    Output,
    atomic_write_bytes,
    check_replaceable,
    write_together,
)
from hexa_pin.io.locks import file_lock_path, hold_lock

#: hexa-pin's note of a package: the files it wrote there (module docstring).
MANIFEST = ".hexa-pin-manifest.json"
MANIFEST_FORMAT = "hexa-pin package manifest 1"
#: Largest manifest read [bytes]: a list of a few dozen relative paths is under 2 kB.
MAX_MANIFEST_BYTES = 64 * 1024


def _named(option: str, folder: Path) -> str:
    return f"{option} {str(folder)!r}"


@contextmanager
def package_lock(folder: Path, option: str = "--package") -> Iterator[None]:
    """Own package folder `folder` (its lock beside it) until the block ends.

    Raises:
        InvalidInputError: the folder's parent does not exist.
        OutputInUseError: another process writes the package; the message names its pid.
    """
    folder = Path(folder)
    if not folder.parent.is_dir():
        raise InvalidInputError(
            f"{_named(option, folder)}: folder {str(folder.parent)!r} does not exist")
    with hold_lock(file_lock_path(folder), _named(option, folder)):
        yield


def listed_files(folder: Path) -> set[str] | None:
    """The files the manifest of `folder` lists (relative POSIX paths), or None when it has
    no manifest of ours (missing, not a regular file, too large or malformed)."""
    path = Path(folder) / MANIFEST
    try:
        st = os.lstat(path)
        if not stat.S_ISREG(st.st_mode) or st.st_size > MAX_MANIFEST_BYTES:
            return None
        data = json.loads(path.read_bytes())
    except (OSError, ValueError, RecursionError):
        return None
    if not isinstance(data, dict) or data.get("format") != MANIFEST_FORMAT:
        return None
    files = data.get("files")
    if not isinstance(files, list) or not all(isinstance(f, str) and _relative(f)
                                              for f in files):
        return None
    return set(files)


def _relative(name: str) -> bool:
    """Whether `name` is a plain relative path inside a folder (no '..', not absolute)."""
    parts = PurePosixPath(name).parts
    return bool(parts) and not PurePosixPath(name).is_absolute() and ".." not in parts


def check_package_dir(folder: Path, names: Sequence[str], force: bool,
                      option: str = "--package") -> None:
    """Refuse a package folder we may not write the files `names` into: no name, its parent
    missing, not a folder, or `check_package_files`'s refusals. Raises InvalidInputError."""
    folder = Path(folder)
    if not folder.name or folder.name in (".", ".."):
        raise InvalidInputError(f"{option} {str(folder)!r} has no folder name; give one")
    if not folder.parent.is_dir():
        raise InvalidInputError(
            f"{option} {str(folder)!r}: folder {str(folder.parent)!r} does not exist")
    if folder.is_symlink() or (folder.exists() and not folder.is_dir()):
        raise InvalidInputError(f"{option} {str(folder)!r} exists and is not a folder")
    check_package_files(folder, names, force, option)


def check_package_files(folder: Path, names: Sequence[str], force: bool,
                        option: str = "--package") -> None:
    """Refuse to write files `names` (relative paths) into package folder `folder` where one
    exists that is not a regular file our manifest lists, or exists without `force`, or lies
    behind anything but a real folder (a symbolic link, a file). A new folder, or one holding
    none of them, is written into."""
    folder = Path(folder)
    if not folder.exists() and not folder.is_symlink():
        return
    for kind, own in OWN_FILES:  # a run's or report's folder is theirs, not a package's
        if any(os.path.lexists(folder / n) for n in own):
            raise InvalidInputError(f"{_named(option, folder)} is a {kind} folder; write the "
                                    "package into a folder of its own")
    ours = listed_files(folder) or set()
    others = sorted(ours - set(names))
    if others:  # another robot's package (or another layout): replacing part of it mixes two
        raise InvalidInputError(
            f"{_named(option, folder)} holds a package hexa-pin wrote with other files "
            f"({', '.join(others[:3])}{', ...' if len(others) > 3 else ''}); remove it or "
            "choose another folder")
    for name in names:
        path = folder / name
        for sub in reversed(path.relative_to(folder).parents[:-1]):
            check_folder(folder / sub, option)
        if not check_replaceable(path, f"{option} file"):
            continue
        if name not in ours:
            why = (f"its {MANIFEST} does not list it" if ours else
                   f"the folder has no {MANIFEST}: it is no package hexa-pin wrote")
            raise InvalidInputError(
                f"{_named(option, folder)}: {name!r} is not a file hexa-pin wrote there ({why}); "
                "--force keeps it: move it away or choose another folder")
        if not force:
            raise InvalidInputError(f"{_named(option, folder)} exists; pass --force to "
                                    "replace the files hexa-pin wrote there")


def check_folder(path: Path, option: str) -> None:
    """Refuse a path where a package needs a real folder: a symbolic link or a file."""
    if path.is_symlink() or (path.exists() and not path.is_dir()):
        raise InvalidInputError(f"{option} {str(path)!r} is not a folder; hexa-pin writes a "
                                "package only into real folders")


def write_package_files(folder: Path, outputs: Sequence[Output], force: bool,
                        option: str = "--package") -> None:
    """Write `outputs` (paths inside `folder`) as the package's files, with its manifest.

    The caller holds `package_lock(folder)`. Checks again (`check_package_files`), makes the
    folders that are missing, writes the manifest, then the files as one set; a failure
    removes the folders it made, if empty. Raises InvalidInputError if refused, OSError
    (filename set) if a write fails.
    """
    folder = Path(folder)
    names = [out.path.relative_to(folder).as_posix() for out in outputs]
    check_package_files(folder, names, force, option)
    ours = listed_files(folder) or set()
    made: list[Path] = []
    try:
        subs = {folder, *(out.path.parent for out in outputs)}
        for sub in sorted(subs, key=lambda p: len(p.parts)):
            check_folder(sub, option)
            if not sub.exists():
                sub.mkdir()
                made.append(sub)
        note = {"format": MANIFEST_FORMAT, "files": sorted(ours | set(names))}
        atomic_write_bytes(folder / MANIFEST, (json.dumps(note, indent=1) + "\n").encode())
        write_together(outputs, True, lock=False)
    except BaseException:
        if folder in made:  # a new package: nothing of it stays
            (folder / MANIFEST).unlink(missing_ok=True)
        for sub in reversed(made):
            with suppress(OSError):
                sub.rmdir()  # only if empty: nothing of the user's goes
        raise


def package_xml(name: str, mark: str, description: str) -> str:
    """A ROS 2 (ament_cmake, REP 149 format 3) package.xml carrying hexa-pin's `mark`.

    Args:
        name: the package's name (REP 144).
        mark: the XML comment that tells a package of ours from any other folder.
        description: its one-paragraph description (XML-safe text).
    """
    return f"""<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd"
  schematypens="http://www.w3.org/2001/XMLSchema"?>
{mark}
<package format="3">
  <name>{name}</name>
  <version>0.1.0</version>
  <description>{description}</description>
  <maintainer email="nobody@example.invalid">hexa-pin user</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
"""


def cmake_lists(name: str, folders: str) -> str:
    """The package's CMakeLists.txt, installing `folders` (e.g. "urdf mjcf") to share/."""
    return f"""cmake_minimum_required(VERSION 3.10)
project({name} NONE)
find_package(ament_cmake REQUIRED)
install(DIRECTORY {folders} DESTINATION share/${{PROJECT_NAME}})
ament_package()
"""


def write_package_set(folder: Path, outputs: Sequence[Output], force: bool,
                      lock: bool = True) -> None:
    """`write_package_files` under the package's lock (unless the caller holds it: `lock`
    False), a failed write one `InvalidInputError` naming the folder."""
    with package_lock(folder) if lock else nullcontext():
        try:
            write_package_files(folder, outputs, force)
        except OSError as exc:
            raise InvalidInputError(
                f"--package {str(folder)!r}: cannot write ({exc.strerror})") from None
