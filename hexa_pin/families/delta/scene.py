"""The Delta in meshcat, drawn from the closed-form kinematics (no URDF, no Pinocchio).

Bodies are meshcat primitives as the Hexa's viewer draws them: discs for the base and the
platform, cylinders between joint centres for the arms, elbow bars and rods. Imported only
when viewing (meshcat is optional).
"""

from __future__ import annotations

from collections.abc import Iterator

import meshcat
import meshcat.animation
import meshcat.geometry as g
import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from hexa_pin.families.delta.design import DeltaDesign
from hexa_pin.families.delta.kinematics import arm_state, inverse_kinematics

Array = NDArray[np.float64]

ROD_COLOUR = 0xE8620C
ARM_COLOUR = 0x2F5FD0
PLATFORM_COLOUR = 0x3AA655
BASE_COLOUR = 0x8C8C96
_Y = np.array([0.0, 1.0, 0.0])


def _segment(a: Array, b: Array) -> Array:
    """4x4 taking meshcat's cylinder (axis y, centred) onto the segment a -> b."""
    rot, _ = Rotation.align_vectors((b - a)[None, :], _Y[None, :])
    T = np.eye(4)
    T[:3, :3] = rot.as_matrix()
    T[:3, 3] = 0.5 * (a + b)
    return T


def _disc(centre: Array) -> Array:
    """A disc (meshcat cylinder along y) in a plane normal to base z, centred at `centre`."""
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("x", 90, degrees=True).as_matrix()
    T[:3, 3] = centre
    return T


def _material(colour: int) -> g.MeshLambertMaterial:
    return g.MeshLambertMaterial(color=colour)


class DeltaScene:
    """The Delta's meshcat objects under `vis["delta"]`, in base axes."""

    def __init__(self, vis: meshcat.Visualizer, design: DeltaDesign) -> None:
        self.vis = vis
        self.design = design
        self.root = vis["delta"]
        r, t = design.link_radius, design.plate_thickness
        self.root["base"].set_object(g.Cylinder(t, design.r_B), _material(BASE_COLOUR))
        self.root["base"].set_transform(_disc(np.array([0.0, 0.0, -t / 2])))
        self.root["platform"].set_object(g.Cylinder(t, design.r_P), _material(PLATFORM_COLOUR))
        for i in range(3):
            self.root[f"arm_{i + 1}"].set_object(g.Cylinder(design.l_a, r), _material(ARM_COLOUR))
            self.root[f"elbow_{i + 1}"].set_object(g.Cylinder(design.w, r),
                                                   _material(ARM_COLOUR))
        for k in range(6):
            self.root[f"rod_{k + 1}"].set_object(g.Cylinder(design.l_b, 0.7 * r),
                                                 _material(ROD_COLOUR))

    def _transforms(self, x: Array) -> Iterator[tuple[str, Array]]:
        d = self.design
        st = arm_state(d, x[None], inverse_kinematics(d, x[None]))
        e, a = d.arm_axes()
        for i in range(3):
            A = d.r_B * e[i]
            B = A + st.b[0, i]
            half = 0.5 * d.w * a[i]
            yield f"arm_{i + 1}", _segment(A, B)
            yield f"elbow_{i + 1}", _segment(B - half, B + half)
            for k, side in ((2 * i + 1, -1.0), (2 * i + 2, 1.0)):
                yield f"rod_{k}", _segment(B + side * half, B + side * half + st.d[0, i])
        yield "platform", _disc(x)

    def show(self, x: Array) -> None:
        """Place the robot at platform position x (3,) [m]."""
        for name, T in self._transforms(x):
            self.root[name].set_transform(T)

    def animate(self, path: Array, fps: int = 30) -> None:
        """Show path[0] and play every position of path (N, 3) [m] as a looping animation."""
        self.show(path[0])
        anim = meshcat.animation.Animation(default_framerate=fps)
        for k, x in enumerate(path):
            with anim.at_frame(self.vis, k) as frame:
                for name, T in self._transforms(x):
                    frame["delta"][name].set_transform(T)
        self.vis.set_animation(anim, play=True, repetitions=0)

    def frame_camera(self, target: Array, distance: float) -> None:
        """Aim meshcat's default camera at `target` from `distance` [m], a little above."""
        self.vis["/Cameras/default"].set_transform(
            np.block([[np.eye(3), np.asarray(target, float)[:, None]], [np.zeros((1, 3)), 1]]))
        eye = distance * np.array([0.8, 0.45, 0.4]) / np.linalg.norm([0.8, 0.45, 0.4])
        self.vis["/Cameras/default/rotated/<object>"].set_property("position", eye.tolist())
