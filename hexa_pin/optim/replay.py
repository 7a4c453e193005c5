"""The evaluation log: what makes a checkpoint plain data and a resume exact.

A checkpoint holds every evaluation of the run so far, in order (the design vectors and the
evaluator's outputs, as float arrays), not the algorithm's objects. A resume builds the
algorithm afresh from the configuration (same seed) and runs it again over the recorded
iterations with `LoggedProblem` serving the recorded outputs for the recorded designs:
evaluation is deterministic and the algorithm's only random numbers come from its seeded
Generator, so it, the Generator and the driver's archive reach exactly the state they had,
and the run continues live from there. Each design asked for must be bit-identical to the
recorded one; if not, the checkpoint belongs to another program or was edited, and is
refused (`CheckpointMismatch`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexa_pin.errors import ModelFileError
from hexa_pin.optim.problem import HexaProblem

Array = NDArray[np.float64]

#: The log's arrays, in the order a checkpoint stores and hashes them.
LOG_ARRAYS = ("X", "values", "margins")


class CheckpointMismatch(ModelFileError):
    """The recorded evaluations are not what the algorithm asks for when run again."""


class EvaluationLog:
    """Evaluations in order: X (N, n_var) and the outputs values (N, K) (the objectives',
    NaN where not computed), margins (N, C).

    The first `recorded` rows came from a checkpoint and are served back (`serve`) until
    they are used up; later rows are appended as they are computed (`append`).
    """

    def __init__(self, arrays: dict[str, Array] | None = None) -> None:
        self._parts: dict[str, list[Array]] = {k: [] for k in LOG_ARRAYS}
        if arrays is not None:
            for key in LOG_ARRAYS:
                self._parts[key].append(np.asarray(arrays[key], dtype=np.float64))
        self.recorded = len(arrays["X"]) if arrays is not None else 0
        self.cursor = 0  # rows of the recorded ones served so far

    @property
    def replaying(self) -> bool:
        return self.cursor < self.recorded

    def __len__(self) -> int:
        return sum(len(part) for part in self._parts["X"])

    def arrays(self) -> dict[str, Array]:
        """The whole log, one array per name (`LOG_ARRAYS`); at least one row needed."""
        if not self._parts["X"]:
            raise ValueError("the evaluation log is empty")
        for parts in self._parts.values():
            if len(parts) > 1:
                parts[:] = [np.concatenate(parts)]
        return {key: parts[0] for key, parts in self._parts.items()}

    def serve(self, X: Array) -> tuple[Array, Array] | None:
        """The recorded outputs for `X` while replaying, else None; CheckpointMismatch if
        `X` is not, bit for bit, the next recorded batch."""
        if not self.replaying:
            return None
        start, stop = self.cursor, self.cursor + len(X)
        rec = self.arrays()
        if stop > self.recorded or rec["X"][start:stop].tobytes() != X.tobytes():
            raise CheckpointMismatch(
                f"the algorithm asks for other designs than recorded (evaluations {start + 1}"
                f"..{stop} of {self.recorded})")
        self.cursor = stop
        return rec["values"][start:stop].copy(), rec["margins"][start:stop].copy()

    def append(self, X: Array, values: Array, margins: Array) -> None:
        for key, value in zip(LOG_ARRAYS, (X, values, margins), strict=True):
            self._parts[key].append(np.array(value, dtype=np.float64))


class LoggedProblem(HexaProblem):
    """A HexaProblem whose evaluations go through an `EvaluationLog` (module docstring)."""

    def __init__(self, log: EvaluationLog, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.log = log
        if log.recorded:
            rec = log.arrays()
            for what, have, want in (("constraints", rec["margins"].shape[1],
                                      len(self.constraint_names)),
                                     ("objectives", rec["values"].shape[1], self.n_obj)):
                if have != want:
                    raise CheckpointMismatch(f"it records {have} {what}, the run has {want}")

    def evaluate_raw(self, X: Array) -> tuple[Array, Array]:
        X = np.ascontiguousarray(np.atleast_2d(X), dtype=np.float64)
        served = self.log.serve(X)
        if served is not None:
            return served
        result = super().evaluate_raw(X)
        self.log.append(X, *result)
        return result
