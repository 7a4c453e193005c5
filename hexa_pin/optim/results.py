"""Read a finished run back: `load_pareto(run_dir)`."""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexa_pin.errors import HexaPinError, ModelFileError
from hexa_pin.families.hexa.design import Design
from hexa_pin.io.inputs import MAX_TEXT_BYTES, read_text
from hexa_pin.optim.folder import PARETO_FILE, RUN_FILE, _read_run_json, pareto_header


@dataclass(frozen=True)
class ParetoFront:
    """The designs of a run's front, in pareto.csv order (the first objective ascending).

    `gammas` are the design vectors as written (re-evaluating them reproduces the values
    bit for bit); `designs` are the same as `Design` objects with the run's layout, mode and
    physical data (θ_P in radians there, so `Design.gamma` may differ in the last bit).
    `objectives` names the columns of `values` (N, K) (the paper's η_J, η_M by default).
    """

    run_dir: Path
    designs: tuple[Design, ...]
    gammas: NDArray[np.float64]  # (N, 5) user units exactly as in pareto.csv
    objectives: tuple[str, ...]
    values: NDArray[np.float64]  # (N, K) in the objectives' units
    config: dict[str, Any]
    layout: str
    mode: str

    def __len__(self) -> int:
        return len(self.designs)

    def value(self, name: str) -> NDArray[np.float64]:
        """(N,) values of objective `name`; ModelFileError if the run did not optimise it."""
        if name not in self.objectives:
            raise ModelFileError(f"{self.run_dir} optimised {', '.join(self.objectives)}, "
                                 f"not {name}")
        return self.values[:, self.objectives.index(name)]

    @property
    def eta_J(self) -> NDArray[np.float64]:
        return self.value("eta_J")

    @property
    def eta_M(self) -> NDArray[np.float64]:
        return self.value("eta_M")


def load_pareto(run_dir: Path | str) -> ParetoFront:
    """The front of the run in `run_dir`; ModelFileError if it is not a run or has no front."""
    run_dir = Path(run_dir)
    meta = _read_run_json(run_dir)
    layout, mode = str(meta.get("layout", "radial")), str(meta.get("mode", "minus"))
    settings = meta["config"].get("settings") or {}
    names = ("link_radius", "plate_thickness", "density")
    physical = {k: float(settings[k]) for k in names if k in settings}
    objectives = _objectives(run_dir, meta)
    header = pareto_header(objectives)
    path = run_dir / PARETO_FILE
    try:
        rows = list(csv.reader(io.StringIO(read_text(path, PARETO_FILE, MAX_TEXT_BYTES, "CSV"),
                                           newline="")))
    except FileNotFoundError:
        status = meta.get("status", "unknown")
        raise ModelFileError(f"{run_dir} has no {PARETO_FILE} (run status: {status})") from None
    except OSError as exc:
        raise ModelFileError(f"cannot read {path}: {exc.strerror}") from None
    except csv.Error as exc:
        raise ModelFileError(f"{path} is not a UTF-8 CSV file ({exc})") from None
    if not rows or tuple(rows[0]) != header:
        raise ModelFileError(f"{path}: header must be {','.join(header)}")
    if len(rows) == 1:
        raise ModelFileError(f"{path} holds no designs: the run found no feasible design")
    k = len(objectives)
    designs, vals, gammas = [], [], []
    for line, row in enumerate(rows[1:], start=2):
        try:
            values = [float(v) for v in row]
            if len(values) != len(header):
                raise ValueError(f"{len(values)} fields")
            bad = [name for name, v in zip(header, values, strict=True) if not math.isfinite(v)]
            if bad:
                raise ValueError(f"{', '.join(bad)} not a finite number")
            designs.append(Design.from_gamma(values[1 + k : 6 + k], layout=layout, mode=mode,
                                             **physical))
        except (ValueError, HexaPinError) as exc:
            raise ModelFileError(f"{path}, line {line}: bad row ({exc})") from None
        vals.append(values[1 : 1 + k])
        gammas.append(values[1 + k : 6 + k])
    v, g = np.array(vals), np.array(gammas)
    v.setflags(write=False)
    g.setflags(write=False)
    return ParetoFront(run_dir, tuple(designs), g, objectives, v, meta["config"], layout, mode)


def _objectives(run_dir: Path, meta: dict[str, Any]) -> tuple[str, ...]:
    """The run's objectives, from its configuration; ModelFileError if run.json's top-level
    list says otherwise (an edited file: which one pareto.csv follows is unknown)."""
    from hexa_pin.optim.folder import load_config

    objectives = load_config(run_dir).objectives
    if meta.get("objectives", list(objectives)) != list(objectives):
        raise ModelFileError(
            f"{run_dir / RUN_FILE}: objectives {meta.get('objectives')!r} differ from its "
            f"configuration's {list(objectives)}")
    return objectives


__all__ = ["RUN_FILE", "ParetoFront", "load_pareto"]
