"""A run folder on disk: run.json, the checkpoint, history.csv and pareto.csv.

A run folder holds

- `run.json`: the configuration (algorithm and its parameters, seed, budget, bounds, the
  evaluator's settings), its hash, package versions, status, evaluations, wall time and the
  final hypervolume;
- `checkpoint.npz`: plain data, rewritten atomically after every iteration: every evaluation
  so far in order (float arrays X, values — the objectives', in run.json's order — and
  margins; `hexa_pin.optim.replay` says why that is the whole state) and `meta`, UTF-8 JSON
  bytes: the format, the configuration hash, the iterations' history rows, the wall time,
  the algorithm's Generator state after the last iteration and a SHA-256 of the arrays. It
  is read with `allow_pickle=False`: nothing in it can run code. (A format-2 checkpoint,
  with eta_J and eta_M for values, is read as its values; `checkpoint.pkl`, a pickle of
  earlier versions, is never loaded.)
- `history.csv`: iteration, evaluations, archive size, hypervolume;
- `pareto.csv`: the archive: rank, the objectives' values (the paper's Table 2 columns by
  default), γ and θ_B, sorted by the first objective.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import math
import platform
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from hexa_pin.errors import InvalidInputError, ModelFileError
from hexa_pin.families.hexa.design import GAMMA_NAMES, Design
from hexa_pin.io.files import atomic_write_bytes
from hexa_pin.io.inputs import (
    MAX_NPZ_BYTES,
    MAX_TEXT_BYTES,
    load_json,
    npz_arrays,
    read_bytes,
    read_text,
)
from hexa_pin.optim.config import RunConfig, _json_default, algorithm_parameters, config_digest
from hexa_pin.optim.objectives import objective

if TYPE_CHECKING:
    from hexa_pin.optim.archive import FrontArchive
    from hexa_pin.optim.replay import EvaluationLog

RUN_FILE = "run.json"
CHECKPOINT_FILE = "checkpoint.npz"
#: The pickled checkpoint of earlier versions: refused, never loaded, replaced by --force.
LEGACY_CHECKPOINT_FILE = "checkpoint.pkl"
HISTORY_FILE = "history.csv"
PARETO_FILE = "pareto.csv"
RUN_FILES = (RUN_FILE, CHECKPOINT_FILE, HISTORY_FILE, PARETO_FILE, LEGACY_CHECKPOINT_FILE)
#: `hexa-pin plot`'s default folder for a run's figures, inside it.
FIGURES_DIR = "figures"

#: pareto.csv's columns around the objectives': rank, then the objectives, then these.
PARETO_DESIGN_COLUMNS = ("r_B", "r_P", "theta_P_deg", "l1", "l2", "theta_B_deg")
PARETO_HEADER = ("rank", "eta_J", "eta_M", *PARETO_DESIGN_COLUMNS)  # the paper's objectives
HISTORY_HEADER = ("iteration", "evaluations", "archive_size", "hypervolume")

CHECKPOINT_FORMAT = "hexa-pin checkpoint 3"
#: The checkpoint's arrays (`hexa_pin.optim.replay.LOG_ARRAYS`) and its JSON.
_ARRAYS = ("X", "values", "margins")
#: Format 2 (before objectives were chosen): eta_J and eta_M where 3 has values.
_FORMATS = {CHECKPOINT_FORMAT: _ARRAYS, "hexa-pin checkpoint 2": ("X", "eta_J", "eta_M", "margins")}
_META = "meta"
_ZIP_MAGIC = b"PK\x03\x04"


def _write_csv(path: Path, header: tuple[str, ...], rows: list[list[Any]]) -> None:
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(header)
    writer.writerows(rows)
    atomic_write_bytes(path, buf.getvalue().encode())


def _num(x: float) -> str:
    return repr(float(x))  # shortest text that reads back to the same float


def pareto_header(objectives: tuple[str, ...]) -> tuple[str, ...]:
    """pareto.csv's header for a run of these objectives."""
    return ("rank", *objectives, *PARETO_DESIGN_COLUMNS)


def pareto_rows(X: np.ndarray, values: np.ndarray, layout: str, mode: str) -> list[list[str]]:
    """Rows of designs X (N, 5) with objective values (N, K): the first objective ascending,
    ties by the second descending (Table 2's order by default: η_J up, η_M down), rank 1..N."""
    order = np.lexsort((-values[:, 1], values[:, 0]))
    rows = []
    for rank, i in enumerate(order, start=1):
        g = X[i]
        theta_b = math.degrees(Design.from_gamma(g, layout=layout, mode=mode).theta_B)
        rows.append([str(rank), *(_num(v) for v in (*values[i], *g, theta_b))])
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
    """A run between iterations: the algorithm, the driver's archive and history, the wall
    time spent, and the log of every evaluation (what a checkpoint stores)."""

    algorithm: Any
    archive: FrontArchive
    history: list[list[float]]
    log: EvaluationLog
    elapsed: float = 0.0


@dataclass(frozen=True)
class Checkpoint:
    """A checkpoint as read back: the evaluation log's arrays and the rest of its state."""

    arrays: dict[str, np.ndarray]
    history: list[list[float]]
    elapsed: float
    rng_state: dict[str, Any]


def _arrays_digest(arrays: dict[str, np.ndarray], keys: tuple[str, ...] = _ARRAYS) -> str:
    sha = hashlib.sha256()
    for key in keys:
        a = np.ascontiguousarray(arrays[key], dtype=np.float64)
        sha.update(f"{key}{a.shape}".encode())
        sha.update(a.tobytes())
    return sha.hexdigest()


@dataclass(frozen=True)
class Snapshot:
    """A run at the end of an iteration, as a checkpoint stores it: the evaluations made so
    far (the first rows of the log), the history, the wall time, the Generator's state."""

    evaluations: int
    history: list[list[float]]
    elapsed: float
    rng_state: dict[str, Any]

    @classmethod
    def of(cls, state: RunState) -> Snapshot:
        return cls(len(state.log), [list(r) for r in state.history], state.elapsed,
                   state.algorithm.random_state.bit_generator.state)


def save_checkpoint(path: Path, digest: str, log: EvaluationLog, snap: Snapshot) -> None:
    """Write the run at `snap` as data only (module docstring), atomically."""
    arrays = {key: a[: snap.evaluations] for key, a in log.arrays().items()}
    meta = {
        "format": CHECKPOINT_FORMAT,
        "config_hash": digest,
        "history": snap.history,
        "elapsed_s": snap.elapsed,
        "rng_state": snap.rng_state,
        "arrays_sha256": _arrays_digest(arrays),
    }
    text = json.dumps(meta, default=_json_default, allow_nan=False).encode()
    buf = io.BytesIO()
    members: dict[str, Any] = {**arrays, _META: np.frombuffer(text, dtype=np.uint8)}
    np.savez(buf, **members)
    atomic_write_bytes(path, buf.getvalue())


def load_checkpoint(path: Path, digest: str) -> Checkpoint:
    """The checkpoint in `path`, read as data (`allow_pickle=False`); ModelFileError if it
    is not one, is corrupt, or belongs to another configuration. The file is left as is."""
    try:
        data = read_bytes(path, "checkpoint", MAX_NPZ_BYTES)
    except OSError as exc:
        raise ModelFileError(f"cannot read checkpoint {path}: {exc.strerror}") from None
    if not data.startswith(_ZIP_MAGIC):
        raise ModelFileError(f"{path} is not a hexa-pin checkpoint (not an .npz); left as is")
    found = npz_arrays(data, f"checkpoint {path} (left as is)")
    keys = next((k for k in _FORMATS.values() if set(found) == {*k, _META}), None)
    if keys is None:
        raise ModelFileError(
            f"{path} is not a hexa-pin checkpoint (arrays {sorted(found)[:8]}); left as is")
    arrays = {key: found[key] for key in keys}
    try:
        text = found[_META].tobytes().decode("utf-8")
    except UnicodeDecodeError:
        raise ModelFileError(f"checkpoint {path} is corrupt (its state is not text); "
                             "left as is") from None
    meta = load_json(text, f"checkpoint {path} (left as is)")
    return _checked(path, digest, arrays, meta)


def _checked(path: Path, digest: str, arrays: dict[str, np.ndarray], meta: Any) -> Checkpoint:
    keys = _FORMATS.get(str(meta.get("format"))) if isinstance(meta, dict) else None
    if keys is None or set(keys) != set(arrays):
        raise ModelFileError(f"{path} is not a hexa-pin checkpoint (format); left as is")
    if any(a.dtype != np.float64 for a in arrays.values()) or \
            _arrays_digest(arrays, keys) != meta.get("arrays_sha256"):
        raise ModelFileError(f"checkpoint {path} is corrupt (checksum mismatch); left as is")
    if "eta_J" in arrays:  # format 2: the paper's two objectives
        if arrays["eta_J"].shape != arrays["eta_M"].shape or arrays["eta_J"].ndim != 1:
            raise ModelFileError(f"checkpoint {path} is malformed (shapes); left as is")
        arrays = {"X": arrays["X"], "margins": arrays["margins"],
                  "values": np.column_stack([arrays["eta_J"], arrays["eta_M"]])}
    stored = str(meta.get("config_hash"))
    if stored != digest:
        raise ModelFileError(
            f"checkpoint {path} belongs to another configuration (hash {stored[:12]} "
            f"!= {digest[:12]} of {RUN_FILE}); left as is"
        )
    n = len(arrays["X"])
    shapes = (arrays["X"].shape == (n, len(GAMMA_NAMES)), arrays["values"].ndim == 2,
              len(arrays["values"]) == n, arrays["margins"].ndim == 2,
              len(arrays["margins"]) == n)
    history, elapsed, rng = meta.get("history"), meta.get("elapsed_s"), meta.get("rng_state")
    if not all(shapes) or not isinstance(history, list) or not isinstance(rng, dict) \
            or not isinstance(elapsed, int | float):
        raise ModelFileError(f"checkpoint {path} is malformed (shapes or state); left as is")
    return Checkpoint(arrays, history, float(elapsed), rng)


def _read_run_json(out: Path) -> dict[str, Any]:
    path = out / RUN_FILE
    if not out.is_dir():
        found = "a file" if out.exists() else "no such folder"
        raise ModelFileError(f"{out} is not a run folder ({found})")
    try:
        data = load_json(read_text(path, RUN_FILE, MAX_TEXT_BYTES, "JSON"), str(path))
    except FileNotFoundError:
        raise ModelFileError(f"{out} holds no run ({RUN_FILE} missing){_runs_below(out)}") from None
    except OSError as exc:
        raise ModelFileError(f"{path} is unreadable: {exc.strerror}") from None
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
        "objectives": list(config.objectives),
        "objective_units": [objective(n).unit for n in config.objectives],
        "objective_senses": [objective(n).sense for n in config.objectives],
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
    if data.get("config_hash") not in (None, config_digest(data["config"])):
        raise ModelFileError(f"{Path(out) / RUN_FILE}: config_hash does not match its config")
    return config


def read_history(run_dir: Path) -> tuple[list[float], list[float]]:
    """(evaluations, hypervolume) columns of a run's history.csv."""
    path = run_dir / HISTORY_FILE
    try:
        text = read_text(path, HISTORY_FILE, MAX_TEXT_BYTES, "CSV")
        rows = list(csv.DictReader(io.StringIO(text, newline="")))
    except FileNotFoundError:
        raise ModelFileError(f"{run_dir} has no {HISTORY_FILE}") from None
    except (OSError, csv.Error) as exc:
        raise ModelFileError(f"cannot read {path} as a UTF-8 CSV file ({exc})") from None
    try:
        return ([float(r["evaluations"]) for r in rows], [float(r["hypervolume"]) for r in rows])
    except (KeyError, ValueError) as exc:
        raise ModelFileError(f"{path}: bad row ({exc})") from None
