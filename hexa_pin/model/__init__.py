"""The Hexa as a multibody: xacro → tree URDF + loop closures → Pinocchio.

`urdf` renders the xacro and writes model files, `closures` reads and writes the closure
YAML kept beside the URDF, `pinocchio_model` builds and assembles the closed-chain model,
`constrained` holds the generic closed-chain algorithms (null-space map, reduced mass,
constrained dynamics) that know nothing about the Hexa. Importing this package does not
import Pinocchio; its submodules that need it do.
"""
