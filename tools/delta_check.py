"""The Delta's closed-form model against Pinocchio at many poses, and the departure of
Codourey's lumped model (and of the exact model less its rods' spin) from it.

    python tools/delta_check.py [--poses 200] [--seed 0]

Poses from `DeltaModel.sample_poses` (seeded); per pose a random platform velocity (σ 2 m/s)
and acceleration (σ 30 m/s²); gravity of the ceiling mount. One relative error throughout,
max |mine - Pinocchio's| / max |Pinocchio's| per pose; the worst and the median over poses
are printed, with the time of the closed form and of the Pinocchio route per pose.
"""

from __future__ import annotations

import argparse
import dataclasses
import tempfile
import time
from pathlib import Path

import numpy as np

from hexa_pin.cli import pipe_safe
from hexa_pin.commands._common import positive_int, seed_int
from hexa_pin.families.delta import dynamics, kinematics
from hexa_pin.families.delta.design import DEFAULT_DELTA, DeltaDesign
from hexa_pin.families.delta.model import DeltaModel
from hexa_pin.families.delta.reference import assemble, pinocchio_delta, reference

FD_STEP = 1e-6  # [m]
#: The IRB 360-1/1130's working range: a cylinder of this diameter and height [m].
ENVELOPE = (1.13, 0.25)


def _envelope_top(design: DeltaDesign) -> float | None:
    """The least z0 [m] (searched in steps of 1 cm from 0.2 m) at which the cylinder
    `ENVELOPE` from z = z0 to z0 + its height (z away from the base) is reached off any
    serial singularity at 24 points on each rim and 2 on its axis; None if at none."""
    from hexa_pin.errors import HexaPinError

    radius, height = ENVELOPE[0] / 2, ENVELOPE[1]
    angles = np.linspace(0.0, 2 * np.pi, 24, endpoint=False)
    for z0 in np.arange(0.2, 1.5, 0.01):
        pts = [[radius * np.cos(t), radius * np.sin(t), z] for t in angles
               for z in (z0, z0 + height)] + [[0.0, 0.0, z0], [0.0, 0.0, z0 + height]]
        try:
            kinematics.jacobian(design, np.array(pts))
        except HexaPinError:
            continue
        return float(z0)
    return None


class _NoSpin(DeltaDesign):
    """The rods without their spin inertia (the term a model that ignores it lacks)."""

    @property
    def rod_inertias(self) -> tuple[float, float]:
        return super().rod_inertias[0], 0.0


def _rel(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    axes = tuple(range(1, a.ndim))
    return np.asarray(np.max(np.abs(a - b), axis=axes) / np.max(np.abs(b), axis=axes))


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--poses", type=positive_int, default=200)
    p.add_argument("--seed", type=seed_int, default=0)
    args = p.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        model = DeltaModel.build(DEFAULT_DELTA, folder=Path(tmp))
        ref = pinocchio_delta(model.urdf)
        x, _ = model.sample_poses(args.poses, seed=args.seed)
        rng = np.random.default_rng(args.seed)
        v = rng.normal(scale=2.0, size=x.shape)
        a = rng.normal(scale=30.0, size=x.shape)
        g = ref.gravity_base
        t0 = time.perf_counter()
        theta = model.inverse_kinematics(x)
        J = model.jacobian(x)
        M = model.mass_matrix(x)
        tau = model.inverse_dynamics(x, None, v, None, a, None, g)
        t_mine = (time.perf_counter() - t0) / len(x)
        st = kinematics.arm_state(model.design, x, theta)
        dth, ddth = kinematics.angle_rates(st, v, a)
        t0 = time.perf_counter()
        refs = [reference(ref, assemble(ref, model.design, x[n], theta[n]), dth[n], ddth[n])
                for n in range(len(x))]
        t_pin = (time.perf_counter() - t0) / len(x)
    fd = np.empty_like(J)
    for k in range(3):
        step = np.zeros(3)
        step[k] = FD_STEP
        fd[:, :, k] = (model.inverse_kinematics(x + step)
                       - model.inverse_kinematics(x - step)) / (2 * FD_STEP)
    pJ = np.array([r.J for r in refs])
    pM = np.array([r.M for r in refs])
    ptau = np.array([r.tau for r in refs])
    energy = 0.5 * np.einsum("ni,nij,nj->n", dth, M, dth)
    pE = np.array([r.energy for r in refs])
    no_spin = _NoSpin(**dataclasses.asdict(model.design))
    rows = [
        ("jacobian (null space)", _rel(J, pJ)),
        ("jacobian_fd (IK, h=1e-6 m)", _rel(J, fd)),
        ("mass (S^T M S)", _rel(M, pM)),
        ("energy", np.abs(energy - pE) / pE),
        ("inverse_dynamics (S^T rnea)", _rel(tau, ptau)),
        ("lumped mass (Codourey)", _rel(dynamics.lumped_mass_matrix(model.design, x), pM)),
        ("lumped inverse_dynamics", _rel(dynamics.lumped_inverse_dynamics(
            model.design, x, v, a, g), ptau)),
        ("mass without rod spin", _rel(dynamics.mass_matrix(no_spin, x), pM)),
        ("inverse_dynamics without rod spin", _rel(dynamics.inverse_dynamics(
            no_spin, x, v, a, g), ptau)),
    ]
    d = model.design
    print(f"default Delta {d.vector.tolist()} m, link radius {d.link_radius} m, density "
          f"{d.density} kg/m^3; {len(x)} poses, seed {args.seed}")
    print(f"masses [kg]: arm {d.arm_mass:.4f}, elbow bar {d.elbow_mass:.4f}, rod "
          f"{d.rod_mass:.4f}, platform {d.platform_mass:.4f}")
    top = _envelope_top(d)
    print(f"reaches the cylinder of {ENVELOPE[0]} m diameter and {ENVELOPE[1]} m height "
          + ("nowhere" if top is None else f"from z = {top:.2f} m below the base"))
    print(f"{'row':36s} {'worst':>10s} {'median':>10s}")
    for name, err in rows:
        print(f"{name:36s} {err.max():10.2e} {np.median(err):10.2e}")
    print(f"per pose: closed form (IK, J, M, tau) {t_mine * 1e6:.1f} us; Pinocchio route "
          f"(projection, S, S^T M S, S^T rnea) {t_pin * 1e3:.2f} ms")
    return 0


if __name__ == "__main__":
    raise SystemExit(pipe_safe(main))
