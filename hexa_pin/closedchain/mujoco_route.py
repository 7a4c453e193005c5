"""The battery's MuJoCo route: an MJCF written from the model's URDF and closures, and
MuJoCo's reduced mass matrix and inverse dynamics at the battery's poses and motions.

`mjcf_spec` compiles the URDF with MuJoCo (static links kept as bodies, so every closure
frame is there), puts a site at each closure frame and closes each loop by an
`<equality><connect site1 site2>`. Two things MuJoCo refuses are mended: a floating joint
below a fixed chain becomes three slides and a ball on its body (`FREE_AS`), and a moving
body without mass (a universal joint's cross) gets `MASSLESS_MASS` and `MASSLESS_INERTIA`.

At a pose: qpos from Pinocchio's assembly (joints by name; a free flyer's q in order),
MuJoCo's own closure Jacobian G from `mj_jac` at the sites, S = null space of G with the
actuated dofs independent, Sᵀ `mj_fullM` S, and Sᵀ `mj_inverse` (constraints off, so the
bias, gravity and inertia forces alone) at q̇ = S θ̇, q̈ = S θ̈ + the closures' drift from `mj_jacDot`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import mujoco  # ImportError when not installed: the battery reports the rows "not run"
import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from hexa_pin.closedchain import assembly as asm
from hexa_pin.closedchain import constrained as cc
from hexa_pin.closedchain.loading import MAX_URDF_BYTES, load_robot_yaml, read_bounded
from hexa_pin.closedchain.pinocchio_route import call
from hexa_pin.closedchain.report import rel_err
from hexa_pin.errors import ModelFileError

Array = NDArray[np.float64]

#: What a massless moving body gets [kg, kg m²]: MuJoCo refuses none. Against bodies of
#: 0.1 kg and 1e-4 kg m² and more it moves M by ~1e-11 relative, below the tolerance 1e-8.
MASSLESS_MASS = 1e-10
MASSLESS_INERTIA = 1e-12
_COMPILER = ('<mujoco><compiler fusestatic="false" discardvisual="true" '
             'balanceinertia="false"/></mujoco>')


#: The suffixes of the joints a free joint becomes: three slides along its body's axes, then
#: a ball (qpos x, y, z, then the quaternion w, x, y, z: Pinocchio's free flyer, in order).
FREE_AS = ("_x", "_y", "_z", "_ball")


def _free_joints_as_slides_and_ball(spec: Any) -> None:
    """Each free joint becomes three slides and a ball on its body, in place: MuJoCo takes a
    free joint only on a body of the world's, and Pinocchio's MJCF parser reads only the
    first tree under the world, so the platform stays below its parent as in the URDF."""
    for body in list(spec.bodies):
        for joint in [j for j in body.joints if j.type == mujoco.mjtJoint.mjJNT_FREE]:
            name = joint.name
            spec.delete(joint)
            for suffix, axis in zip(FREE_AS[:3], np.eye(3), strict=True):
                body.add_joint(name=name + suffix, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=axis)
            body.add_joint(name=name + FREE_AS[3], type=mujoco.mjtJoint.mjJNT_BALL)


def _without_geometry(text: str) -> str:
    """The URDF without its links' visual and collision shapes (meshes at package:// URIs
    MuJoCo cannot open among them): the battery's rows need the inertias alone."""
    import xml.etree.ElementTree as ET  # bounded text; expat (>= 2.4) caps entity expansion

    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise ModelFileError(f"the URDF is not well-formed XML: {exc}") from None
    for link in root.iter("link"):
        for shape in [*link.findall("visual"), *link.findall("collision")]:
            link.remove(shape)
    return ET.tostring(root, encoding="unicode")


def mjcf_spec(urdf: Path, closures: Path, geometry: bool = True) -> Any:
    """A `mujoco.MjSpec` of the URDF with its loops closed (the module's doc); `.to_xml()`
    is the MJCF text; without `geometry`, of the URDF's bodies alone (`_without_geometry`).
    Raises `ModelFileError` when MuJoCo cannot read or compile it."""
    text = read_bounded(urdf, MAX_URDF_BYTES, "URDF")
    if not geometry:
        text = _without_geometry(text)
    spec_yaml = load_robot_yaml(closures)
    head = text.find(">", text.find("<robot"))
    try:
        spec = mujoco.MjSpec.from_string(text[: head + 1] + _COMPILER + text[head + 1:])
        spec.copy_during_attach = True
        _free_joints_as_slides_and_ball(spec)
        for body in spec.bodies:
            if body.name != "world" and body.mass == 0 and len(body.joints) > 0:
                body.explicitinertial = True
                body.mass, body.inertia = MASSLESS_MASS, [MASSLESS_INERTIA] * 3
        for k, (a, b) in enumerate(spec_yaml.closed_loop):
            for name in (a, b):
                spec.body(name).add_site(name=f"closure_{k}_{name}")
            spec.add_equality(type=mujoco.mjtEq.mjEQ_CONNECT, objtype=mujoco.mjtObj.mjOBJ_SITE,
                              name1=f"closure_{k}_{a}", name2=f"closure_{k}_{b}",
                              name=f"closure_{k}")
        spec.compile()
    except (ValueError, AttributeError) as exc:
        raise ModelFileError(f"MuJoCo cannot compile {Path(urdf).name} with its closures: "
                             f"{str(exc).splitlines()[0]}") from None
    return spec


class _Mujoco:
    """A compiled model (`mjcf_spec(...).compile()`, or a loaded MJCF's) and the index maps
    from Pinocchio's configuration."""

    def __init__(self, model: Any, mech: asm.Mechanism, names: tuple[str, ...],
                 base: str) -> None:
        self.model = model
        # every constraint off (loops, limits, contacts): Sᵀ qfrc_inverse is then the
        # actuators' share of the inertia, bias and gravity forces alone
        self.model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)
        self.data = mujoco.MjData(self.model)
        self.mech = mech
        self.base = self.model.body(base).id if _has_body(self.model, base) else 0
        self.actuated = np.array([self.model.jnt_dofadr[self.model.joint(n).id] for n in names])
        self.sites = [(int(self.model.eq_obj1id[e]), int(self.model.eq_obj2id[e]))
                      for e in range(self.model.neq)]

    def set_q(self, q: Array) -> None:
        m, pm = self.model, self.mech.chain.model
        d = self.mech.chain.data
        pin.forwardKinematics(pm, d, q)
        mujoco.mj_kinematics(m, self.data)
        W = pin.SE3(self.data.xmat[self.base].reshape(3, 3).copy(),
                    self.data.xpos[self.base].copy())
        for j in range(1, pm.njoints):
            if _has_joint(m, pm.names[j] + FREE_AS[0]):  # a free flyer as slides and ball
                idx = pm.joints[j].idx_q
                for k, suffix in enumerate(FREE_AS[:3]):
                    self.data.qpos[m.jnt_qposadr[m.joint(pm.names[j] + suffix).id]] = q[idx + k]
                adr = m.jnt_qposadr[m.joint(pm.names[j] + FREE_AS[3]).id]
                self.data.qpos[adr:adr + 4] = [q[idx + 6], *q[idx + 3:idx + 6]]
                continue
            jid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, pm.names[j])
            if jid < 0:
                raise ModelFileError(f"joint {pm.names[j]!r} is not in MuJoCo's model")
            adr = m.jnt_qposadr[jid]
            if m.jnt_type[jid] == mujoco.mjtJoint.mjJNT_FREE:
                pose = W * d.oMi[j]
                quat = pin.Quaternion(pose.rotation).coeffs()
                self.data.qpos[adr:adr + 7] = [*pose.translation, quat[3], *quat[:3]]
            else:
                self.data.qpos[adr] = q[pm.joints[j].idx_q]

    def closure_jacobian(self, derivative: bool) -> Array:
        fn = mujoco.mj_jacDot if derivative else mujoco.mj_jac
        m, d = self.model, self.data
        rows = []
        for sa, sb in self.sites:
            ja, jb = np.zeros((3, m.nv)), np.zeros((3, m.nv))
            fn(m, d, ja, None, d.site_xpos[sa], m.site_bodyid[sa])
            fn(m, d, jb, None, d.site_xpos[sb], m.site_bodyid[sb])
            rows.append(ja - jb)
        return np.vstack(rows)


def _has_body(model: Any, name: str) -> bool:
    return bool(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name) >= 0)


def _has_joint(model: Any, name: str) -> bool:
    return bool(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name) >= 0)


def _at_pose(mj: _Mujoco, q: Array, dtheta: Array, ddtheta: Array) -> tuple[Array, Array]:
    m, d = mj.model, mj.data
    mj.set_q(q)
    mujoco.mj_forward(m, d)
    G = mj.closure_jacobian(False)
    S = cc.null_space_from_jacobian(G, mj.actuated)
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, M)
    d.qvel[:] = S @ dtheta
    mujoco.mj_forward(m, d)
    drift = mj.closure_jacobian(True) @ d.qvel
    dep = np.setdiff1d(np.arange(m.nv), mj.actuated)
    qacc = np.zeros(m.nv)
    qacc[mj.actuated] = ddtheta
    qacc[dep] = -np.linalg.solve(G[:, dep], G[:, mj.actuated] @ ddtheta + drift)
    d.qacc[:] = qacc
    mujoco.mj_inverse(m, d)
    return cc.project_mass(M, S), S.T @ d.qfrc_inverse


def errors(model: Any, mech: asm.Mechanism, refs: Any, x: Array, R: Array | None,
           ) -> dict[str, tuple[Array | None, str]]:
    """`mujoco_mass` and `mujoco_inverse_dynamics` per pose (NaN where not assembled)."""
    names = load_robot_yaml(Path(model.closures)).name_mot
    mj = _Mujoco(mjcf_spec(Path(model.urdf), Path(model.closures), geometry=False).compile(),
                 mech, names, model.base_frame)
    ok = refs.assembled
    N, n = len(x), mech.n
    M_mj, tau_mj = np.full((N, n, n), np.nan), np.full((N, n), np.nan)
    for k in np.flatnonzero(ok):
        M_mj[k], tau_mj[k] = _at_pose(mj, refs.q[k], refs.dtheta[k], refs.ddtheta[k])
    out: dict[str, tuple[Array | None, str]] = {}
    xs, Rs = x[ok], None if R is None else R[ok]
    full = np.full(N, np.nan)
    if callable(getattr(model, "mass_matrix", None)):
        full[ok] = rel_err(call(model, "mass_matrix", (len(xs), n, n), xs, Rs), M_mj[ok])
        out["mujoco_mass"] = (full.copy(), "M vs S^T mj_fullM S")
    else:
        out["mujoco_mass"] = (None, "M vs S^T mj_fullM S")
    if callable(getattr(model, "inverse_dynamics", None)):
        pick = (None, None) if refs.omega is None else (refs.omega[ok], refs.alpha[ok])
        tau = call(model, "inverse_dynamics", (len(xs), n), xs, Rs, refs.v[ok], pick[0],
                   refs.a[ok], pick[1], refs.gravity)
        full[ok] = rel_err(tau, tau_mj[ok])
        out["mujoco_inverse_dynamics"] = (full, "tau vs S^T mj_inverse")
    else:
        out["mujoco_inverse_dynamics"] = (None, "tau vs S^T mj_inverse")
    return out
