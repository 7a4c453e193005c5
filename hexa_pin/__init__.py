"""hexa-pin: verify, optimise and export designs of closed-chain (parallel) robots: the Hexa,
the Delta, and any closed chain whose analytic model a user brings."""

from hexa_pin.closedchain import ClosedChainModel, verify_model
from hexa_pin.cycle.task import Task, load_task
from hexa_pin.cycle.timing import CycleResult, cycle_time
from hexa_pin.errors import HexaPinError
from hexa_pin.families.hexa.constraints import ConstraintLimits
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.inverse_dynamics import inverse_dynamics
from hexa_pin.families.hexa.kinematics import forward_kinematics, inverse_kinematics, jacobian
from hexa_pin.families.hexa.loads import Payload
from hexa_pin.families.hexa.mass_matrix import mass_matrix
from hexa_pin.families.hexa.motion import motor_motion
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60
from hexa_pin.families.hexa.workspace import Workspace
from hexa_pin.indices import GlobalIndices, IndexSettings, evaluate_gammas, global_indices
from hexa_pin.volume import WorkspaceVolume, workspace_volume

__version__ = "0.1.0"

__all__ = [
    "PAPER_DESIGN_60",
    "ClosedChainModel",
    "ConstraintLimits",
    "CycleResult",
    "Design",
    "GlobalIndices",
    "HexaPinError",
    "IndexSettings",
    "Payload",
    "Task",
    "Workspace",
    "WorkspaceVolume",
    "__version__",
    "cycle_time",
    "evaluate_gammas",
    "forward_kinematics",
    "global_indices",
    "inverse_dynamics",
    "inverse_kinematics",
    "jacobian",
    "load_task",
    "mass_matrix",
    "motor_motion",
    "verify_model",
    "workspace_volume",
]
