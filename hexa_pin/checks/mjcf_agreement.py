"""Cross-check of the MJCF export: MuJoCo and Pinocchio-from-MJCF against the analytic M.

Both libraries read the same MJCF (`hexa_pin.families.hexa.model.mjcf`). Each gives the mass matrix
M of
its open tree (nv = 24: six motors, twelve universal-joint hinges, the platform's six) and
the Jacobian G (18 × nv) of the six `connect` closures. With the motor rates as coordinates
(a) and the other rates dependent (d), G_a θ̇ + G_d q̇_d = 0 gives the null-space map
S = [I; -G_d⁻¹ G_a] and the reduced mass matrix Sᵀ M S, which must equal hexa-pin's exact
analytic `mass_matrix`. Three independent computations of one number: the analytic
kinetic-energy derivation, MuJoCo's composite-rigid-body M with its constraint Jacobian,
and Pinocchio's CRBA with its own MJCF parser and constraint models.

MuJoCo and Pinocchio are imported lazily, inside the functions that need them.
"""

from __future__ import annotations

import tempfile
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexa_pin.checks.mujoco_tolerances import MJCF_REL_TOL as MJCF_REL_TOL
from hexa_pin.errors import VerificationError, require
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.kinematics import rotation_from_rpy_deg
from hexa_pin.families.hexa.mass_matrix import mass_matrix
from hexa_pin.families.hexa.model.mjcf import (
    DEFAULT_REFERENCE,
    AssembledPose,
    assembled_pose,
    mjcf_string,
)

Array = NDArray[np.float64]

#: The closures evaluated at the assembled joint values must vanish to rounding [m]; a wrong
#: anchor or joint convention shows up here as millimetres.
CLOSURE_TOL = 1e-10

#: Poses the default check visits besides the reference: off-centre, high, low, tilted.
DEFAULT_POSES: tuple[tuple[tuple[float, float, float], tuple[float, float, float]], ...] = (
    ((0.0, 0.0, 0.30), (0.0, 0.0, 0.0)),
    ((0.03, -0.02, 0.27), (0.0, 0.0, 0.0)),
    ((-0.04, 0.01, 0.34), (5.0, -4.0, 8.0)),
    ((0.02, 0.04, 0.31), (-6.0, 3.0, -10.0)),
)


def reduced_mass_matrix(M: Array, G: Array, motor_dofs: Sequence[int]) -> Array:
    """Sᵀ M S with S the closure null-space map in motor-rate coordinates."""
    from hexa_pin.closedchain.constrained import null_space_from_jacobian, project_mass

    return project_mass(M, null_space_from_jacobian(G, motor_dofs))


def _rel(a: Array, b: Array) -> float:
    return float(np.linalg.norm(a - b) / np.linalg.norm(b))


# ---- MuJoCo ------------------------------------------------------------------------------
def set_mujoco_pose(model: Any, data: Any, pose: AssembledPose) -> list[int]:
    """Write `pose` into MuJoCo's qpos (the MJCF's joints by name); the motors' dof indices."""
    qpos = data.qpos
    motors = []
    for k in range(1, 7):
        jm = model.joint(f"motor_{k}")
        qpos[jm.qposadr[0]] = pose.motor[k - 1]
        motors.append(int(jm.dofadr[0]))
        for s, suffix in enumerate("ab"):
            qpos[model.joint(f"ujoint_{k}_{suffix}").qposadr[0]] = pose.ujoint[k - 1, s]
    for s, axis in enumerate("xyz"):
        qpos[model.joint(f"platform_{axis}").qposadr[0]] = pose.slide[s]
    adr = model.joint("platform_ball").qposadr[0]
    qpos[adr : adr + 4] = pose.ball_wxyz
    return motors


def mujoco_reduced(xml: str, pose: AssembledPose) -> tuple[Array, float]:
    """(reduced M (6, 6), worst closure residual [m]) from MuJoCo at `pose`."""
    mujoco: Any = require("mujoco", "mujoco", "the MuJoCo check")

    model = mujoco.MjModel.from_xml_string(xml)
    model.opt.jacobian = mujoco.mjtJacobian.mjJAC_DENSE
    data = mujoco.MjData(model)
    motors = set_mujoco_pose(model, data, pose)
    mujoco.mj_forward(model, data)
    M = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, M)
    rows = data.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY
    G = np.asarray(data.efc_J).reshape(data.nefc, model.nv)[rows]
    residual = float(np.max(np.abs(data.efc_pos[rows])))
    if G.shape[0] != 18:
        raise VerificationError(f"MuJoCo reports {G.shape[0]} closure rows, expected 18")
    return reduced_mass_matrix(M, G, motors), residual


# ---- Pinocchio from MJCF -------------------------------------------------------------------
def _pin_q(pin: Any, model: Any, pose: AssembledPose) -> Array:
    q = pin.neutral(model)
    for jid in range(1, model.njoints):
        name, jm = model.names[jid], model.joints[jid]
        i = jm.idx_q
        if name.startswith("motor_"):
            k = int(name.split("_")[1]) - 1
            q[i] = pose.motor[k]  # like MuJoCo: the parser folds `ref` into the placement
        elif name.startswith("Composite_ujoint_"):
            k = int(name.split("_")[2]) - 1
            q[i : i + 2] = pose.ujoint[k]
        elif name.startswith("Composite_platform"):
            w, x, y, z = pose.ball_wxyz
            q[i : i + 7] = [*pose.slide, x, y, z, w]
        else:
            raise VerificationError(f"unexpected joint {name!r} in the MJCF model")
    return np.asarray(q)


def pinocchio_reduced(xml: str, pose: AssembledPose) -> tuple[Array, float]:
    """(reduced M (6, 6), worst closure residual [m]) from Pinocchio's MJCF parser."""
    import pinocchio as pin

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "hexa.xml"
        path.write_text(xml)
        model, cmodels = pin.buildModelAndLegacyConstraintsFromMJCF(str(path))
    if len(cmodels) != 6:
        raise VerificationError(f"Pinocchio parsed {len(cmodels)} closures, expected 6")
    data = model.createData()
    cdatas = pin.StdVec_RigidConstraintData()
    for cm in cmodels:
        cdatas.append(cm.createData())
    q = _pin_q(pin, model, pose)
    M = pin.crba(model, data, q)
    M = np.triu(M) + np.triu(M, 1).T  # crba fills the upper triangle
    pin.initConstraintDynamics(model, data, cmodels, cdatas)
    pin.forwardKinematics(model, data, q)
    pin.computeJointJacobians(model, data, q)
    residual = 0.0
    for cm, cd in zip(cmodels, cdatas, strict=True):
        cm.calc(model, data, cd)
        gap = cd.oMc1.translation - cd.oMc2.translation
        residual = max(residual, float(np.max(np.abs(gap))))
    G = pin.getConstraintsJacobian(model, data, cmodels, cdatas)
    motors = [model.joints[model.getJointId(f"motor_{k}")].idx_v for k in range(1, 7)]
    return reduced_mass_matrix(M, np.asarray(G), motors), residual


# ---- the agreement report ------------------------------------------------------------------
@dataclass(frozen=True)
class MjcfCase:
    """One design at one pose: relative errors of each library's M against the analytic M."""

    gamma: tuple[float, ...]
    layout: str
    position: tuple[float, float, float]
    rpy_deg: tuple[float, float, float]
    mujoco_rel: float
    pinocchio_rel: float
    mujoco_vs_pinocchio_rel: float
    closure_residual: float  # [m], worst over both libraries


@dataclass(frozen=True)
class MjcfAgreement:
    cases: tuple[MjcfCase, ...]
    tolerance: float = MJCF_REL_TOL

    @property
    def worst_mujoco(self) -> float:
        return max(c.mujoco_rel for c in self.cases)

    @property
    def worst_pinocchio(self) -> float:
        return max(c.pinocchio_rel for c in self.cases)

    @property
    def worst_closure(self) -> float:
        return max(c.closure_residual for c in self.cases)

    @property
    def ok(self) -> bool:
        return (
            max(self.worst_mujoco, self.worst_pinocchio) <= self.tolerance
            and self.worst_closure <= CLOSURE_TOL
        )

    def to_dict(self) -> dict[str, object]:
        """The worst figures and every case, for `--json` output."""
        return {
            "tolerance": self.tolerance,
            "closure_tolerance_m": CLOSURE_TOL,
            "worst_mujoco_rel": self.worst_mujoco,
            "worst_pinocchio_mjcf_rel": self.worst_pinocchio,
            "worst_closure_m": self.worst_closure,
            "ok": self.ok,
            "cases": [asdict(c) for c in self.cases],
        }

    def summary(self) -> str:
        layouts = sorted({c.layout for c in self.cases})
        designs = len({(c.gamma, c.layout) for c in self.cases})
        return (
            f"MJCF export, {designs} designs ({', '.join(layouts)}), {len(self.cases)} poses: "
            f"worst relative error of the reduced M vs analytic: MuJoCo {self.worst_mujoco:.2e}, "
            f"Pinocchio-MJCF {self.worst_pinocchio:.2e} (tolerance {self.tolerance:g}); "
            f"worst closure residual {self.worst_closure:.1e} m"
        )


def check_mjcf(
    designs: Sequence[Design],
    poses: Sequence[tuple[ArrayLike, ArrayLike]] = DEFAULT_POSES,
    reference: ArrayLike = DEFAULT_REFERENCE,
) -> MjcfAgreement:
    """Write each design's MJCF at `reference`, then compare M at each (position, rpy_deg)."""
    cases = []
    for design in designs:
        xml = mjcf_string(design, reference)
        for position, rpy in poses:
            R = rotation_from_rpy_deg(rpy)
            pose = assembled_pose(design, position, R, reference)
            M = mass_matrix(design, np.asarray(position, float), R, model="exact")
            m_mj, res_mj = mujoco_reduced(xml, pose)
            m_pin, res_pin = pinocchio_reduced(xml, pose)
            cases.append(
                MjcfCase(
                    gamma=tuple(round(float(g), 10) for g in design.gamma),
                    layout=design.layout,
                    position=tuple(float(v) for v in np.ravel(position)),  # type: ignore[arg-type]
                    rpy_deg=tuple(float(v) for v in np.ravel(rpy)),  # type: ignore[arg-type]
                    mujoco_rel=_rel(m_mj, M),
                    pinocchio_rel=_rel(m_pin, M),
                    mujoco_vs_pinocchio_rel=_rel(m_mj, m_pin),
                    closure_residual=max(res_mj, res_pin),
                )
            )
    return MjcfAgreement(tuple(cases))
