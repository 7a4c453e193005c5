"""What the explorer's server accepts: requests for its own origin, small JSON bodies, typed
fields, and export folders under one root.

A web page on any site can make the browser send requests to 127.0.0.1, and one whose name
it re-points at 127.0.0.1 (DNS rebinding) can read the answers as its own. So the server
answers only requests whose `Host` is its own address (`allowed_hosts`), takes a
state-changing request only with an `Origin` of that address and a JSON body (which no
plain form or `text/plain` request can send without the browser asking first), and writes a
package only under the folder it was given (`export_folder`).

Bodies are read with a size cap (`MAX_BODY_BYTES`, which the server also gives tornado) and a
depth cap checked before parsing (`parse_body`), so that no body costs more than a small,
fixed amount. Every field is type-checked: a bad one is `BadField`, naming it (a 400).
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from hexa_pin.errors import InvalidInputError

#: Largest request body [bytes]: a request holds γ, a pose and a folder name, well under
#: 1 kB; 64 kB leaves room for any of them and bounds what one request may cost.
MAX_BODY_BYTES = 64 * 1024
#: Deepest nesting of JSON arrays and objects in a body: the deepest request the page sends,
#: {"gamma": [...]}, is 2 deep.
MAX_JSON_DEPTH = 4
#: Longest name of one folder in a path [bytes of UTF-8]: NAME_MAX of Linux's and macOS's
#: file systems; a longer one fails in the operating system (ENAMETOOLONG).
NAME_MAX_BYTES = 255
#: Longest export folder path [characters]: a few nested folders of ordinary names.
MAX_FOLDER_CHARS = 1024
#: How much of a refused value a message shows [characters].
SHOWN_CHARS = 60
#: The media type of a state-changing request's body.
JSON_TYPE = "application/json"

_STRING = re.compile(r'"(?:[^"\\]|\\.)*"', re.DOTALL)
_OPEN, _CLOSE = np.frombuffer(b"[{", np.uint8), np.frombuffer(b"]}", np.uint8)


class BadField(InvalidInputError):
    """A request field (or the body itself, `field` "body") that the server refuses: a 400
    whose message names it."""

    def __init__(self, field: str, message: str) -> None:
        super().__init__(message)
        self.field = field


def shown(value: Any) -> str:
    """`value` as a message shows it: its repr, cut to SHOWN_CHARS characters."""
    text = repr(value)
    return text if len(text) <= SHOWN_CHARS else f"{text[:SHOWN_CHARS]}... ({len(text)} chars)"


def allowed_hosts(host: str, port: int) -> frozenset[str]:
    """The `Host` values (lower case) of a server listening on host:port: 127.0.0.1 and
    localhost on that port, and the address it was given (an IPv6 one in brackets)."""
    given = f"[{host}]" if ":" in host else host
    return frozenset(f"{name.lower()}:{port}" for name in ("127.0.0.1", "localhost", given))


def origin_refusal(method: str, host: str | None, origin: str | None,
                   content_type: str | None, allowed: frozenset[str]) -> str | None:
    """Why a request is not for this server's own origin (module docstring), or None.

    Args:
        method: the HTTP method; a GET or HEAD changes nothing and needs no Origin.
        host, origin, content_type: the request's headers (None when missing).
        allowed: `allowed_hosts` of the server.
    """
    if host is None or host.lower() not in allowed:
        return (f"Host {shown(host)} is not this server's address "
                f"({', '.join(sorted(allowed))}); open the URL explore printed")
    if method in ("GET", "HEAD"):
        return None
    if origin is None or origin.lower() != f"http://{host.lower()}":
        return f"Origin {shown(origin)} is not this server's (http://{host}): refused"
    media = (content_type or "").split(";")[0].strip().lower()
    if media != JSON_TYPE:
        return f"Content-Type {shown(content_type)} must be {JSON_TYPE}"
    return None


def _depth(text: str) -> int:
    """The deepest nesting of arrays and objects in JSON `text` (brackets inside strings left
    out), in one pass of numpy over its bytes."""
    bare = np.frombuffer(_STRING.sub("", text).encode("utf-8"), dtype=np.uint8)
    steps = np.isin(bare, _OPEN).astype(np.int64) - np.isin(bare, _CLOSE)
    return int(np.max(np.cumsum(steps), initial=0))


def _no_constant(name: str) -> None:
    raise ValueError(f"{name} is not a JSON number")


def parse_body(raw: bytes) -> dict[str, Any]:
    """A request body as a JSON object (an empty body: {}); BadField "body" if it is over
    MAX_BODY_BYTES, nested deeper than MAX_JSON_DEPTH, not JSON, or not an object."""
    if len(raw) > MAX_BODY_BYTES:
        raise BadField("body", f"body of {len(raw)} bytes is over {MAX_BODY_BYTES}")
    try:
        text = raw.decode("utf-8") if raw else "{}"
    except UnicodeDecodeError:
        raise BadField("body", "body is not UTF-8 text") from None
    brackets = text.count("[") + text.count("{")  # few: no need to look closer
    if brackets > MAX_JSON_DEPTH and (deep := _depth(text)) > MAX_JSON_DEPTH:
        raise BadField("body", f"body nests {deep} deep; at most {MAX_JSON_DEPTH} allowed")
    try:
        data = json.loads(text, parse_constant=_no_constant)
    except ValueError as exc:
        raise BadField("body", f"body is not JSON ({shown(str(exc))})") from None
    if not isinstance(data, dict):
        raise BadField("body", f"body must be a JSON object, got {type(data).__name__}")
    return data


def boolean(data: dict[str, Any], key: str, default: bool = False) -> bool:
    """Field `key`: a JSON boolean (`default` when missing or null)."""
    value = data.get(key)
    if value is None:
        return default
    if not isinstance(value, bool):
        raise BadField(key, f"{key} must be true or false, got {shown(value)}")
    return value


def numbers(data: dict[str, Any], key: str, n: int) -> list[float]:
    """Field `key`: a JSON array of `n` finite numbers."""
    value = data.get(key)
    if not (isinstance(value, list) and len(value) == n and all(
            isinstance(v, int | float) and not isinstance(v, bool) for v in value)):
        raise BadField(key, f"{key} must be an array of {n} numbers, got {shown(value)}")
    out = [float(v) for v in value]
    if not all(math.isfinite(v) for v in out):
        raise BadField(key, f"{key} must be {n} finite numbers, got {shown(value)}")
    return out


def optional_int(data: dict[str, Any], key: str) -> int | None:
    """Field `key`: a JSON integer, or null / missing (None)."""
    value = data.get(key)
    if value is not None and (isinstance(value, bool) or not isinstance(value, int)):
        raise BadField(key, f"{key} must be an integer or null, got {shown(value)}")
    return value


def folder_text(data: dict[str, Any], key: str) -> str:
    """Field `key`: a folder path as a JSON string of printable characters, each folder name
    at most NAME_MAX_BYTES, the whole at most MAX_FOLDER_CHARS."""
    value = data.get(key)
    if not isinstance(value, str) or not value.strip():
        raise BadField(key, f"{key} must be a folder name (a non-empty string), got "
                       f"{shown(value)}")
    if len(value) > MAX_FOLDER_CHARS:
        raise BadField(key, f"{key} of {len(value)} characters is over {MAX_FOLDER_CHARS}")
    if any(ord(c) < 32 or ord(c) == 127 for c in value):
        raise BadField(key, f"{key} {shown(value)} holds a control character (NUL, a line "
                       "break...): give a plain folder name")
    try:
        parts = [len(p.encode("utf-8")) for p in Path(value).parts]
    except UnicodeEncodeError:
        raise BadField(key, f"{key} {shown(value)} is not valid text") from None
    if max(parts, default=0) > NAME_MAX_BYTES:
        raise BadField(key, f"{key} {shown(value)} has a name of {max(parts)} bytes; at most "
                       f"{NAME_MAX_BYTES} allowed")
    return value


def export_folder(text: str, root: Path, key: str = "folder") -> Path:
    """The folder `text` names (relative ones under `root`), refused (BadField) unless it lies
    under `root`, symbolic links resolved: the page writes there and nowhere else."""
    top = root.resolve()
    target = Path(text) if Path(text).is_absolute() else top / text
    parent = target.parent.resolve()
    if target.name in ("", ".", "..") or not parent.is_relative_to(top):
        raise BadField(key, f"{key} {shown(text)} is outside the export folder {str(top)!r}; "
                       "give one inside it (or start explore with --export-dir)")
    return parent / target.name


@dataclass(frozen=True)
class ExportRequest:
    """An export the page asks for, checked: where, whether to replace a package of ours,
    and the design (a front rank whose γ it is, or a slider's γ)."""

    folder: Path
    force: bool
    rank: int | None
    gamma: list[float]


def export_request(data: dict[str, Any], root: Path) -> ExportRequest:
    """The fields of an /api/export body, checked (BadField naming the first bad one)."""
    folder = export_folder(folder_text(data, "folder"), root)
    return ExportRequest(folder=folder, force=boolean(data, "force"),
                         rank=optional_int(data, "rank"), gamma=numbers(data, "gamma", 5))
