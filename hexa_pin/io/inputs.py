"""Reading input files bounded: a size cap before anything is read, regular files only, and
parsers whose work is bounded by the file's size.

Every file hexa-pin reads from a path a user names (task files, run folders, checkpoints,
closures files) goes through here:

- `read_bytes`: the path must be a regular file (a FIFO, socket or device is refused from
  its `stat`, before it is opened, so a FIFO with no writer never blocks a command) no
  larger than its cap; it is opened with O_NONBLOCK and read in chunks, so Ctrl-C stops it;
- `load_yaml`: PyYAML's safe loader (data, never code) with at most `MAX_YAML_ALIASES`
  aliases and `MAX_NODES` nodes once they are expanded (a "billion laughs" file is refused
  after a few hundred nodes, not after gigabytes), nesting at most `MAX_DEPTH` deep, a
  duplicate key refused (naming it) instead of silently last-wins, integers of at most
  `MAX_INT_DIGITS` digits, and YAML 1.2's floats (`3e-3` is a float, not text);
- `load_json`: the same depth and integer bounds for JSON;
- `npz_arrays`: the arrays of an .npz, read as data (`allow_pickle=False`), each array's
  declared shape checked against the cap before it is read.

Every refusal is one `ModelFileError` line naming the file, the limit and what to change.
"""

from __future__ import annotations

import io
import json
import os
import re
import stat
import zipfile
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from hexa_pin.errors import ModelFileError
from hexa_pin.io.budget import MEMORY_BUDGET_BYTES, product, size_text

#: A task or closures file [bytes]: the largest task allowed (`hexa_pin.cycle.path.MAX_WAYPOINTS`
#: waypoints and orientations of three 20-character numbers) is ~0.3 MiB; PyYAML's
#: pure-Python parser (the bounds need its composer) reads ~0.2 MiB/s (4 MiB of waypoint
#: rows in 18.6 s), so this is ~5 s at most.
MAX_YAML_BYTES = 2**20
#: A run's run.json, pareto.csv or history.csv, or a URDF [bytes]: 64 MiB, where a run's
#: files are kilobytes to a few MiB (a front of 10 000 designs is ~1.5 MiB). Parsed into
#: Python objects a file costs up to ~20x its size (JSON's "1," is a 28-byte int and an
#: 8-byte pointer), so a parse stays within a third of the memory budget.
MAX_TEXT_BYTES = MEMORY_BUDGET_BYTES // 64
#: A checkpoint (.npz of float64 arrays, ~0.2 kB per evaluation) [bytes]: a quarter of the
#: memory budget, ~5 million evaluations.
MAX_NPZ_BYTES = MEMORY_BUDGET_BYTES // 4
#: Nesting of JSON arrays/objects and YAML sequences/mappings: hexa-pin's own files nest
#: at most 5 deep; a recursive parser is far from the interpreter's stack limit here.
MAX_DEPTH = 32
#: YAML aliases (`*name`) a file may use: hexa-pin writes none; a few for a user's own
#: shorthand.
MAX_YAML_ALIASES = 64
#: YAML nodes once aliases are expanded: an alias repeats its whole anchored tree, so a few
#: aliases of aliases are billions of nodes (what a consumer of the data would build);
#: a million is ten times the largest task.
MAX_NODES = 1_000_000
#: Digits of an integer: a seed or a generator's 128-bit state has at most 39.
MAX_INT_DIGITS = 64

_CHUNK = 1 << 20
_KINDS = ((stat.S_ISDIR, "folder"), (stat.S_ISFIFO, "FIFO"), (stat.S_ISSOCK, "socket"),
          (stat.S_ISCHR, "character device"), (stat.S_ISBLK, "block device"))


def _refuse_special(mode: int, path: Path, what: str) -> None:
    if not stat.S_ISREG(mode):
        kind = next((name for test, name in _KINDS if test(mode)), "special file")
        raise ModelFileError(f"{what} {str(path)!r} is a {kind}, not a regular file; "
                             "hexa-pin reads only regular files")


def _refuse_size(size: int, limit: int, path: Path, what: str) -> None:
    if size > limit:
        raise ModelFileError(
            f"{what} {str(path)!r} is {size_text(size)}, over the cap of {size_text(limit)} "
            f"for this kind of file (hexa_pin.io.inputs); it cannot be one hexa-pin reads")


def read_bytes(path: str | Path, what: str, limit: int) -> bytes:
    """The contents of a user-named file, bounded (module docstring).

    Args:
        path: the file.
        what: what it is, for messages ("task file", "run.json").
        limit: the most bytes it may hold.

    Returns:
        its bytes.

    Raises:
        FileNotFoundError: there is nothing at `path` (callers say what was expected).
        ModelFileError: not a regular file (a FIFO, device, socket or folder), or larger
            than `limit`.
        OSError: the read failed (filename set).
    """
    p = Path(path)
    st = os.stat(p)  # follows a link: a link to /dev/zero is refused as the device it names
    _refuse_special(st.st_mode, p, what)
    _refuse_size(st.st_size, limit, p, what)
    # O_NONBLOCK: if the path was swapped for a FIFO since the stat, open does not block
    fd = os.open(p, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    try:
        st = os.fstat(fd)
        _refuse_special(st.st_mode, p, what)
        _refuse_size(st.st_size, limit, p, what)
        chunks, total = [], 0
        while True:  # in chunks: Ctrl-C between two stops the read
            chunk = os.read(fd, min(_CHUNK, limit + 1 - total))
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
            if total > limit:  # grown since the stat
                _refuse_size(total, limit, p, what)
    except OSError as exc:
        raise OSError(exc.errno, exc.strerror, str(p)) from None
    finally:
        os.close(fd)
    return b"".join(chunks)


def read_text(path: str | Path, what: str, limit: int, kind: str = "text") -> str:
    """`read_bytes` decoded as UTF-8 (ModelFileError naming the `kind` of file expected,
    "CSV", "YAML", if it is not)."""
    data = read_bytes(path, what, limit)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ModelFileError(f"{what} {str(path)!r} is not a UTF-8 {kind} file (byte "
                             f"{exc.start})") from None


def short(value: object, width: int = 60) -> str:
    """repr(value), cut to about `width` characters: a message stays one short line
    whatever a file holds."""
    import reprlib

    r = reprlib.Repr()  # never builds the whole repr of a huge or deep value
    r.maxlist = r.maxtuple = r.maxdict = r.maxset = 4
    r.maxstring = r.maxother = r.maxlong = 40
    r.maxlevel = 3
    text = r.repr(value)
    return text if len(text) <= width else text[: width - 3] + "..."


class _Refused(yaml.YAMLError):
    """A bound of this module exceeded while parsing (its text is the message)."""


# YAML 1.2's floats: PyYAML resolves YAML 1.1's, which need a dot ("3e-3" would be text).
_FLOAT_1_2 = re.compile(r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
    |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
    |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
    |[-+]?\.(?:inf|Inf|INF)
    |\.(?:nan|NaN|NAN))$""", re.X)


class _BoundedLoader(yaml.SafeLoader):
    """SafeLoader with the bounds of the module docstring."""

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self.aliases = 0
        self.depth = 0

    def compose_node(self, parent: Any, index: Any) -> Any:
        if self.check_event(yaml.AliasEvent):
            self.aliases += 1
            if self.aliases > MAX_YAML_ALIASES:
                raise _Refused(f"more than {MAX_YAML_ALIASES} aliases (*name); write the "
                               "values out")
        self.depth += 1
        try:
            if self.depth > MAX_DEPTH:
                raise _Refused(f"nested more than {MAX_DEPTH} levels deep")
            return super().compose_node(parent, index)
        finally:
            self.depth -= 1

    def construct_document(self, node: Any) -> Any:
        _check_expanded(node)
        return super().construct_document(node)

    def construct_mapping(self, node: Any, deep: bool = False) -> Any:
        seen: set[Any] = set()
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue
            key = self.construct_object(key_node, deep=True)
            try:
                duplicate = key in seen
                seen.add(key)
            except TypeError:  # unhashable: SafeConstructor names it
                continue
            if duplicate:
                line = key_node.start_mark.line + 1
                raise _Refused(f"duplicate key {short(key)} at line {line}; give each key once")
        return super().construct_mapping(node, deep=deep)

    def construct_yaml_int(self, node: Any) -> Any:
        digits = sum(c.isdigit() for c in str(node.value))
        if digits > MAX_INT_DIGITS:
            raise _Refused(f"an integer of {digits} digits at line {node.start_mark.line + 1}"
                           f" (at most {MAX_INT_DIGITS})")
        return super().construct_yaml_int(node)


_BoundedLoader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT_1_2,
                                     list("-+0123456789."))
_BoundedLoader.add_constructor("tag:yaml.org,2002:int", _BoundedLoader.construct_yaml_int)


def _check_expanded(root: Any) -> None:
    """Refuse a document whose nodes, aliases expanded, are more than MAX_NODES (counted
    once per distinct node, its size memoised: linear in the file)."""
    sizes: dict[int, int] = {}
    stack: list[tuple[Any, bool]] = [(root, False)]
    while stack:
        node, done = stack.pop()
        if id(node) in sizes:
            continue
        children = (node.value if isinstance(node, yaml.SequenceNode) else
                    [n for pair in node.value for n in pair]
                    if isinstance(node, yaml.MappingNode) else [])
        if done:
            sizes[id(node)] = 1 + sum(sizes[id(c)] for c in children)
            if sizes[id(node)] > MAX_NODES:
                raise _Refused(f"more than {MAX_NODES:,} values once its aliases are expanded")
        else:
            stack.append((node, True))
            stack.extend((c, False) for c in children if id(c) not in sizes)


def load_yaml(text: str, source: str) -> Any:
    """YAML text as plain data, bounded (module docstring).

    Raises:
        ModelFileError: not valid YAML, or over a bound, in one line naming `source`.
    """
    loader = _BoundedLoader(text)
    try:
        return loader.get_single_data()
    except _Refused as exc:
        raise ModelFileError(f"{source}: refused: {exc}") from None
    except yaml.YAMLError as exc:
        first = str(exc).strip().splitlines()
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        raise ModelFileError(f"{source}: not valid YAML{where} "
                             f"({first[0] if first else type(exc).__name__})") from None
    finally:
        loader.dispose()


def load_yaml_mapping(text: str, source: str) -> dict[Any, Any]:
    """`load_yaml` of a document whose top level must be a mapping.

    Raises:
        ModelFileError: as `load_yaml`, or a top level of another kind.
    """
    doc = load_yaml(text, source)
    if not isinstance(doc, dict):
        raise ModelFileError(f"{source}: top level must be a mapping, got {type(doc).__name__}")
    return doc


def _json_int(text: str) -> int:
    if len(text.lstrip("-")) > MAX_INT_DIGITS:
        raise _Refused(f"an integer of {len(text.lstrip('-'))} digits (at most "
                       f"{MAX_INT_DIGITS})")
    return int(text)


def _depth(value: Any) -> int:
    """The nesting depth of parsed JSON (iterative: no recursion on a deep value)."""
    deepest, stack = 0, [(value, 1)]
    while stack:
        item, level = stack.pop()
        if isinstance(item, dict | list):
            deepest = max(deepest, level)
            if level <= MAX_DEPTH:  # only containers go on the stack: a flat list costs none
                stack.extend((v, level + 1) for v in
                             (item.values() if isinstance(item, dict) else item)
                             if isinstance(v, dict | list))
    return deepest


def load_json(text: str | bytes, source: str) -> Any:
    """JSON as plain data, nested at most MAX_DEPTH deep, integers of at most
    MAX_INT_DIGITS digits.

    Raises:
        ModelFileError: not valid JSON or over a bound, in one line naming `source`.
    """
    try:
        value = json.loads(text, parse_int=_json_int)
    except _Refused as exc:
        raise ModelFileError(f"{source}: refused: {exc}") from None
    except RecursionError:
        raise ModelFileError(f"{source}: refused: nested more than {MAX_DEPTH} levels deep"
                             ) from None
    except (ValueError, UnicodeDecodeError) as exc:
        raise ModelFileError(f"{source} is unreadable: not valid JSON ({exc})") from None
    if _depth(value) > MAX_DEPTH:
        raise ModelFileError(f"{source}: refused: nested more than {MAX_DEPTH} levels deep")
    return value


def npz_arrays(data: bytes, source: str, limit: int = MAX_NPZ_BYTES) -> dict[str, np.ndarray]:
    """The arrays of an .npz's bytes, read as data (no pickle), every member's declared
    shape checked against `limit` bytes in all before it is read.

    Raises:
        ModelFileError: not an .npz, a member that is not a plain array (objects would need
        pickle) or arrays declaring more than `limit` bytes.
    """
    try:
        total = 0.0
        with zipfile.ZipFile(io.BytesIO(data)) as zf:
            for info in zf.infolist():
                with zf.open(info) as member:
                    total += _declared_bytes(member, info.filename, source)
                if total > limit:
                    raise ModelFileError(
                        f"{source}: its arrays declare {size_text(total)}, over the cap of "
                        f"{size_text(limit)} (hexa_pin.io.inputs.MAX_NPZ_BYTES)")
        with np.load(io.BytesIO(data), allow_pickle=False) as npz:
            return {key: npz[key] for key in npz.files}
    except ModelFileError:
        raise
    except ValueError as exc:
        if "pickle" in str(exc):
            raise ModelFileError(f"{source} holds pickled objects, which hexa-pin never "
                                 "loads") from None
        raise ModelFileError(f"{source} is corrupt ({short(str(exc), 80)})") from None
    except (zipfile.BadZipFile, OSError, EOFError, KeyError) as exc:
        raise ModelFileError(f"{source} is corrupt or truncated ({short(str(exc), 80)})"
                             ) from None


def _declared_bytes(member: Any, name: str, source: str) -> float:
    """Bytes the .npy header of `member` declares (its shape times its item size)."""
    from numpy.lib import format as npy

    version = npy.read_magic(member)
    reader = npy.read_array_header_1_0 if version == (1, 0) else npy.read_array_header_2_0
    shape, _, dtype = reader(member, max_header_size=10_000)
    if dtype.hasobject:
        raise ModelFileError(f"{source}: {name} holds pickled objects, which hexa-pin "
                             "never loads")
    return product([float(n) for n in shape]) * dtype.itemsize
