"""The Clavel Delta: three rotary arms, each driving a parallelogram of two rods.

`design.DeltaDesign` (the design vector and bodies), `kinematics` (closed-form IK, J, FK),
`dynamics` (M and τ exactly from the bodies, and Codourey's lumped model), `model.DeltaModel`
(the `hexa_pin.closedchain.ClosedChainModel` of a design, with its URDF and robot.yaml).
"""

from hexa_pin.families.delta.design import DEFAULT_DELTA, DeltaDesign

__all__ = ["DEFAULT_DELTA", "DeltaDesign"]
