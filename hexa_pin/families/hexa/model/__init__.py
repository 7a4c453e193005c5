"""The Hexa as a multibody: xacro → tree URDF + loop closures → Pinocchio.

`urdf` renders the xacro and writes model files, `closures` reads and writes the closure
YAML kept beside the URDF, `constrained` holds the generic closed-chain algorithms
(projection, null-space map, reduced mass, constrained dynamics, inverse dynamics) that know
nothing about the Hexa, `pinocchio_model` builds and assembles the Hexa on them, `mjcf`
writes the MuJoCo model and `package` a description package. Importing this package does
not import Pinocchio; the submodules that need it do.
"""
