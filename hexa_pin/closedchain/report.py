"""The battery's report: one row per check, poses binned by conditioning.

Relative error, the one definition every row but `closure` and `power_balance` uses:
`max|A - B| / max|B|` over the entries of a pose's matrix or vector, A the model's, B the
independent reference (Pinocchio, MuJoCo, or for `jacobian_fd` the central differences);
a row reports its worst pose. `closure` is absolute ([m], [rad]); `power_balance` divides
|τ·θ̇ - d(T + V)/dt| by Σ|τ_i θ̇_i|, the power's scale, which a scalar B could not give.
"""

from __future__ import annotations

import itertools
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]

#: Edges of the conditioning bins: the reciprocal condition number of the closure
#: Jacobian's dependent block (LAPACK's 1-norm estimate). Below 1e-4 a pose is near a
#: parallel singularity, where every route loses digits in proportion.
RCOND_EDGES = (1e-2, 1e-3, 1e-4, 1e-5)
NOT_GIVEN = "not given"
NOT_RUN = "not run"


def rel_err(a: Array, b: Array) -> Array:
    """max|a - b| / max|b| per pose over the trailing axes: a, b (N, ...) -> (N,)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    axes = tuple(range(1, a.ndim))
    diff = np.abs(a - b).max(axis=axes) if axes else np.abs(a - b)
    scale = np.abs(b).max(axis=axes) if axes else np.abs(b)
    return np.asarray(diff / np.where(scale > 0, scale, 1.0), dtype=float)


def bin_labels() -> tuple[str, ...]:
    hi = [f"rcond >= {RCOND_EDGES[0]:g}"]
    mid = [f"{lo:g} <= rcond < {up:g}" for up, lo in itertools.pairwise(RCOND_EDGES)]
    return (*hi, *mid, f"rcond < {RCOND_EDGES[-1]:g}")


def bin_index(rcond: Array) -> NDArray[np.intp]:
    """The bin (0 best-conditioned) of each pose's rcond."""
    edges = np.asarray(RCOND_EDGES)
    return np.asarray((np.asarray(rcond)[:, None] < edges[None, :]).sum(axis=1), dtype=np.intp)


@dataclass(frozen=True)
class Bin:
    """One conditioning bin of a row: its label, its poses and their worst error."""

    label: str
    poses: int
    worst: float | None


@dataclass(frozen=True)
class Row:
    """One check of the battery.

    Attributes:
        name: the check (`tolerances.TOLERANCES`' keys).
        status: "pass", "FAIL", "not given" (the model lacks the method) or "not run"
            (e.g. MuJoCo is not installed).
        worst: the worst pose's error, None when not given or not run.
        tolerance: the named tolerance it is held to.
        passed: True, False, or None when not given or not run (never a pass).
        worst_pose: index, x [m], R and rcond of the worst pose, or None.
        bins: the error per conditioning bin.
        note: what was compared, or why the row was not run.
    """

    name: str
    status: str
    worst: float | None
    tolerance: float
    passed: bool | None
    worst_pose: dict[str, Any] | None
    bins: tuple[Bin, ...]
    note: str


def make_row(name: str, tolerance: float, errors: Array | None, x: Array, R: Array | None,
             rcond: Array, note: str, status: str = NOT_GIVEN) -> Row:
    """A row from per-pose errors (N,) (None: `status`). NaN marks a pose left out (its
    assembly failed, which the `closure` row reports); an infinite error fails."""
    if errors is None:
        return Row(name, status, None, tolerance, None, None, (), note)
    kept = ~np.isnan(errors)
    if not np.any(kept):
        return Row(name, NOT_RUN, None, tolerance, None, None, (),
                   note + " (no pose assembled)")
    err = np.where(kept, errors, -np.inf)
    k = int(np.argmax(err))
    which = np.where(kept, bin_index(rcond), -1)
    bins = tuple(
        Bin(label, int(np.sum(which == b)),
            float(err[which == b].max()) if np.any(which == b) else None)
        for b, label in enumerate(bin_labels()))
    pose = {"index": k, "x": x[k].tolist(), "R": None if R is None else R[k].tolist(),
            "rcond": float(rcond[k])}
    ok = bool(err[k] <= tolerance)
    return Row(name, "pass" if ok else "FAIL", float(err[k]), tolerance, ok, pose, bins, note)


@dataclass(frozen=True)
class BatteryReport:
    """The battery's rows for one model at `poses` poses (seed `seed`).

    `passed` is True when no row failed; rows not given or not run are listed, never passed.
    """

    rows: tuple[Row, ...]
    poses: int
    seed: int
    dof: int

    @property
    def passed(self) -> bool:
        return not any(r.passed is False for r in self.rows)

    @property
    def failures(self) -> tuple[str, ...]:
        return tuple(r.name for r in self.rows if r.passed is False)

    def row(self, name: str) -> Row:
        """The row called `name` (KeyError if none)."""
        for r in self.rows:
            if r.name == name:
                return r
        raise KeyError(name)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: `rows` (each with name, worst, tolerance, passed, worst_pose, ...)
        and `passed`."""
        return {"poses": self.poses, "seed": self.seed, "dof": self.dof,
                "rows": [asdict(r) for r in self.rows], "passed": self.passed}

    def table(self) -> str:
        """The report for people: a row per check, then the bins of the failing rows."""
        lines = [f"{self.poses} poses, seed {self.seed}; relative error max|A-B|/max|B| "
                 "per pose, worst pose",
                 f"{'check':26} {'worst':>10} {'tolerance':>10}  {'status':9} worst pose"]
        for r in self.rows:
            worst = "-" if r.worst is None else f"{r.worst:10.3e}"
            where = ""
            if r.worst_pose is not None:
                x = ", ".join(f"{v:.4g}" for v in r.worst_pose["x"])
                where = f"#{r.worst_pose['index']} x=({x}) rcond {r.worst_pose['rcond']:.2g}"
            lines.append(f"{r.name:26} {worst:>10} {r.tolerance:10.0e}  {r.status:9} {where}")
        lines.append("per conditioning bin: poses, and the row nearest (or most over) its "
                     "tolerance")
        for i, label in enumerate(bin_labels()):
            cells = [(w / r.tolerance, w, r.name) for r in self.rows if r.bins
                     for w in (r.bins[i].worst,) if w is not None]
            count = next((r.bins[i].poses for r in self.rows if r.bins), 0)
            top = ""
            if cells:
                ratio, w_top, name = max(cells)
                top = f"{name} {w_top:.3e} ({ratio:.2g} x tolerance)"
            lines.append(f"  {label:24} {count:5d}  {top}")
        lines.append("PASSED" if self.passed else "FAILED: " + ", ".join(self.failures))
        return "\n".join(lines)
