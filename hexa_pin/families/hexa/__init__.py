"""The Hexa: its design (`design`, `paper`), kinematics, mass matrix, inverse dynamics,
constraints and pose sets, and its multibody model files (`model`: xacro → URDF + closures →
Pinocchio, MJCF, description package)."""
