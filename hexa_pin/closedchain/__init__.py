"""Generic closed-chain code: any robot given as a tree URDF plus Gepetto's `robot.yaml`.

Nothing here imports a robot family; families (the Hexa, the Delta) plug in through
`ClosedChainModel`.
"""

from hexa_pin.closedchain.protocol import OPTIONAL_METHODS, ClosedChainModel

__all__ = ["OPTIONAL_METHODS", "ClosedChainModel"]
