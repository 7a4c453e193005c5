"""A run folder on disk: run.json, the checkpoint, history.csv and pareto.csv.

A run folder holds

- `run.json`: the configuration (algorithm and its parameters, seed, budget, bounds, the
  evaluator's settings), its hash, package versions, status, evaluations, wall time and the
  final hypervolume;
- `checkpoint.pkl`: the pickled algorithm (its population and numpy Generator included) and
  the driver's archive and history, behind a header carrying the configuration hash and a
  SHA-256 of the payload, rewritten atomically after every iteration;
- `history.csv`: iteration, evaluations, archive size, hypervolume;
- `pareto.csv`: the archive, the paper's Table 2 columns plus θ_B, sorted by η_J.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import math
import pickle
import platform
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from hexa_pin.design import GAMMA_NAMES, Design
from hexa_pin.errors import InvalidInputError, ModelFileError
from hexa_pin.files import atomic_write_bytes
from hexa_pin.optim.config import RunConfig, _json_default, algorithm_parameters

if TYPE_CHECKING:
    from hexa_pin.optim.archive import FrontArchive

RUN_FILE = "run.json"
CHECKPOINT_FILE = "checkpoint.pkl"
HISTORY_FILE = "history.csv"
PARETO_FILE = "pareto.csv"
RUN_FILES = (RUN_FILE, CHECKPOINT_FILE, HISTORY_FILE, PARETO_FILE)

PARETO_HEADER = ("rank", "eta_J", "eta_M", "r_B", "r_P", "theta_P_deg", "l1", "l2", "theta_B_deg")
HISTORY_HEADER = ("iteration", "evaluations", "archive_size", "hypervolume")

_MAGIC = b"hexa-pin checkpoint v1\n"


def _write_csv(path: Path, header: tuple[str, ...], rows: list[list[Any]]) -> None:
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(header)
    writer.writerows(rows)
    atomic_write_bytes(path, buf.getvalue().encode())


def _num(x: float) -> str:
    return repr(float(x))  # shortest text that reads back to the same float


def pareto_rows(archive: FrontArchive, layout: str, mode: str) -> list[list[str]]:
    """Table 2 rows: η_J ascending (ties by η_M descending), rank 1..N."""
    eta = -archive.F
    order = np.lexsort((-eta[:, 1], eta[:, 0]))
    rows = []
    for rank, i in enumerate(order, start=1):
        g = archive.X[i]
        theta_b = math.degrees(Design.from_gamma(g, layout=layout, mode=mode).theta_B)
        rows.append([str(rank), *(_num(v) for v in (*eta[i], *g, theta_b))])
    return rows


def package_versions() -> dict[str, str]:
    from importlib.metadata import PackageNotFoundError, version

    out = {"python": platform.python_version()}
    for name in ("hexa-pin", "numpy", "pymoo", "scipy"):
        try:
            out[name] = version(name)
        except PackageNotFoundError:
            out[name] = "unknown"
    return out


@dataclass
class RunState:
    """What a checkpoint holds besides the configuration."""

    algorithm: Any
    archive: FrontArchive
    history: list[list[float]]
    elapsed: float = 0.0


def save_checkpoint(path: Path, digest: str, state: RunState) -> None:
    payload = pickle.dumps(state, protocol=pickle.HIGHEST_PROTOCOL)
    header = _MAGIC + digest.encode() + b"\n" + hashlib.sha256(payload).hexdigest().encode()
    atomic_write_bytes(path, header + b"\n" + payload)


def load_checkpoint(path: Path, digest: str) -> RunState:
    """The state in `path`; ModelFileError if it is corrupt or from another configuration."""
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise ModelFileError(f"cannot read checkpoint {path}: {exc.strerror}") from None
    if not data.startswith(_MAGIC):
        raise ModelFileError(f"{path} is not a hexa-pin checkpoint (bad header); left as is")
    parts = data[len(_MAGIC) :].split(b"\n", 2)
    if len(parts) != 3:
        raise ModelFileError(f"checkpoint {path} is truncated; left as is")
    stored_digest, payload_hash, payload = parts[0].decode(errors="replace"), parts[1], parts[2]
    if hashlib.sha256(payload).hexdigest().encode() != payload_hash:
        raise ModelFileError(f"checkpoint {path} is corrupt (checksum mismatch); left as is")
    if stored_digest != digest:
        raise ModelFileError(
            f"checkpoint {path} belongs to another configuration (hash {stored_digest[:12]} "
            f"!= {digest[:12]} of {RUN_FILE}); left as is"
        )
    try:
        state = pickle.loads(payload)
    except Exception as exc:  # any unpickling failure means the file is unusable
        raise ModelFileError(f"checkpoint {path} cannot be loaded: {exc}; left as is") from None
    if not isinstance(state, RunState):
        raise ModelFileError(f"checkpoint {path} holds no run state; left as is")
    return state


def _read_run_json(out: Path) -> dict[str, Any]:
    path = out / RUN_FILE
    if not out.is_dir():
        found = "a file" if out.exists() else "no such folder"
        raise ModelFileError(f"{out} is not a run folder ({found})")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ModelFileError(f"{out} holds no run ({RUN_FILE} missing){_runs_below(out)}") from None
    except (OSError, ValueError) as exc:
        raise ModelFileError(f"{path} is unreadable: {exc}") from None
    if not isinstance(data, dict) or not isinstance(data.get("config"), dict):
        raise ModelFileError(f"{path} has no 'config' object")
    return data


def _runs_below(folder: Path) -> str:
    """A hint naming the runs one or two levels down (`reproduce` keeps them in runs/)."""
    found = sorted({p.parent for pattern in (f"*/{RUN_FILE}", f"*/*/{RUN_FILE}")
                    for p in folder.glob(pattern)})
    if not found:
        return ""
    more = f" and {len(found) - 1} more" if len(found) > 1 else ""
    return f"; it has runs below it, e.g. {found[0]}{more}"


def _write_run_json(out: Path, config: RunConfig, status: str, **extra: Any) -> None:
    layout, mode = config.layout_mode()
    doc = {
        "status": status,
        "config": config.to_json(),
        "config_hash": config.digest(),
        "layout": layout,
        "mode": mode,
        "variables": list(GAMMA_NAMES),
        "objectives": ["eta_J", "eta_M"],
        "algorithm_parameters": algorithm_parameters(config),
        "versions": package_versions(),
        **extra,
    }
    text = json.dumps(doc, indent=2, default=_json_default, allow_nan=False) + "\n"
    atomic_write_bytes(out / RUN_FILE, text.encode())


def load_config(out: Path | str) -> RunConfig:
    data = _read_run_json(Path(out))
    try:
        config = RunConfig.from_json(data["config"])
    except (TypeError, InvalidInputError) as exc:
        raise ModelFileError(f"{Path(out) / RUN_FILE}: bad configuration: {exc}") from None
    if data.get("config_hash") not in (None, config.digest()):
        raise ModelFileError(f"{Path(out) / RUN_FILE}: config_hash does not match its config")
    return config


def read_history(run_dir: Path) -> tuple[list[float], list[float]]:
    """(evaluations, hypervolume) columns of a run's history.csv."""
    path = run_dir / HISTORY_FILE
    try:
        with path.open(newline="", encoding="utf-8") as handle:
            rows = list(csv.DictReader(handle))
    except FileNotFoundError:
        raise ModelFileError(f"{run_dir} has no {HISTORY_FILE}") from None
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise ModelFileError(f"cannot read {path} as a UTF-8 CSV file ({exc})") from None
    try:
        return ([float(r["evaluations"]) for r in rows], [float(r["hypervolume"]) for r in rows])
    except (KeyError, ValueError) as exc:
        raise ModelFileError(f"{path}: bad row ({exc})") from None
