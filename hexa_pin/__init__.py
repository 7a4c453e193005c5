"""hexa-pin: verify, optimise and export designs of the 6-DOF Hexa parallel robot."""

from hexa_pin.design import PAPER_DESIGN_60, Design
from hexa_pin.errors import HexaPinError
from hexa_pin.kinematics import forward_kinematics, inverse_kinematics, jacobian

__version__ = "0.1.0"

__all__ = [
    "PAPER_DESIGN_60",
    "Design",
    "HexaPinError",
    "__version__",
    "forward_kinematics",
    "inverse_kinematics",
    "jacobian",
]
