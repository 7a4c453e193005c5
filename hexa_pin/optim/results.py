"""Read a finished run back: `load_pareto(run_dir)`."""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexa_pin.design import Design
from hexa_pin.errors import HexaPinError, ModelFileError
from hexa_pin.optim.folder import PARETO_FILE, PARETO_HEADER, RUN_FILE, _read_run_json


@dataclass(frozen=True)
class ParetoFront:
    """The designs of a run's front, in pareto.csv order (η_J ascending).

    `gammas` are the design vectors as written (re-evaluating them reproduces the η values
    bit for bit); `designs` are the same as `Design` objects with the run's layout, mode and
    physical data (θ_P in radians there, so `Design.gamma` may differ in the last bit).
    """

    run_dir: Path
    designs: tuple[Design, ...]
    gammas: NDArray[np.float64]  # (N, 5) user units exactly as in pareto.csv
    eta_J: NDArray[np.float64]
    eta_M: NDArray[np.float64]
    config: dict[str, Any]
    layout: str
    mode: str

    def __len__(self) -> int:
        return len(self.designs)


def load_pareto(run_dir: Path | str) -> ParetoFront:
    """The front of the run in `run_dir`; ModelFileError if it is not a run or has no front."""
    run_dir = Path(run_dir)
    meta = _read_run_json(run_dir)
    layout, mode = str(meta.get("layout", "radial")), str(meta.get("mode", "minus"))
    settings = meta["config"].get("settings") or {}
    names = ("link_radius", "plate_thickness", "density")
    physical = {k: float(settings[k]) for k in names if k in settings}
    path = run_dir / PARETO_FILE
    try:
        with path.open(newline="", encoding="utf-8") as handle:
            rows = list(csv.reader(handle))
    except FileNotFoundError:
        status = meta.get("status", "unknown")
        raise ModelFileError(f"{run_dir} has no {PARETO_FILE} (run status: {status})") from None
    except OSError as exc:
        raise ModelFileError(f"cannot read {path}: {exc.strerror}") from None
    except (UnicodeDecodeError, csv.Error) as exc:
        raise ModelFileError(f"{path} is not a UTF-8 CSV file ({exc})") from None
    if not rows or tuple(rows[0]) != PARETO_HEADER:
        raise ModelFileError(f"{path}: header must be {','.join(PARETO_HEADER)}")
    if len(rows) == 1:
        raise ModelFileError(f"{path} holds no designs: the run found no feasible design")
    designs, eta, gammas = [], [], []
    for line, row in enumerate(rows[1:], start=2):
        try:
            values = [float(v) for v in row]
            if len(values) != len(PARETO_HEADER):
                raise ValueError(f"{len(values)} fields")
            bad = [name for name, v in zip(PARETO_HEADER, values, strict=True)
                   if not math.isfinite(v)]
            if bad:
                raise ValueError(f"{', '.join(bad)} not a finite number")
            designs.append(Design.from_gamma(values[3:8], layout=layout, mode=mode, **physical))
        except (ValueError, HexaPinError) as exc:
            raise ModelFileError(f"{path}, line {line}: bad row ({exc})") from None
        eta.append(values[1:3])
        gammas.append(values[3:8])
    e, g = np.array(eta), np.array(gammas)
    e.setflags(write=False)
    g.setflags(write=False)
    return ParetoFront(run_dir, tuple(designs), g, e[:, 0], e[:, 1], meta["config"], layout, mode)


__all__ = ["RUN_FILE", "ParetoFront", "load_pareto"]
