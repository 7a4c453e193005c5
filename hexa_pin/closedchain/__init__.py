"""Generic closed-chain code: any robot given as a tree URDF plus Gepetto's `robot.yaml`.

Nothing here imports a robot family; families (the Hexa, the Delta) plug in through
`ClosedChainModel`. `verify_model` runs the battery (`hexa_pin.closedchain.battery`);
importing this package does not import Pinocchio or MuJoCo.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from hexa_pin.closedchain.protocol import OPTIONAL_METHODS, ClosedChainModel

if TYPE_CHECKING:
    from hexa_pin.closedchain.report import BatteryReport

__all__ = ["OPTIONAL_METHODS", "ClosedChainModel", "verify_model"]


def verify_model(model: ClosedChainModel, poses: tuple[Any, Any] | None = None,
                 n_poses: int = 20, seed: int = 0) -> BatteryReport:
    """Check `model` against Pinocchio (and MuJoCo) built from its own URDF and closures.

    Args:
        model: a `ClosedChainModel`.
        poses: (x (N, 3) [m], R (N, 3, 3) or None) to check, or None: `n_poses` poses from
            the model's `sample_poses`, else by FK from random actuated angles.
        n_poses: how many poses to sample.
        seed: seeds the sampling and the random motions.

    Returns:
        A frozen `BatteryReport`: `.rows` (name, worst, tolerance, passed, worst pose, bins),
        `.passed`, `.table()`, `.to_dict()`.

    Raises:
        InvalidInputError, ModelFileError, ConvergenceError: see
        `hexa_pin.closedchain.battery.verify_model`.
    """
    from hexa_pin.closedchain.battery import verify_model as run

    return run(model, poses=poses, n_poses=n_poses, seed=seed)
