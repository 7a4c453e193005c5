"""The Hexa in meshcat, drawn from the analytic leg state (no URDF, no Pinocchio).

The only module that imports meshcat. Bodies are meshcat primitives: a disc for the base and
the platform, cylinders between joint centres for arms and rods, spheres at the joints. Each
object is created once in its own frame and moved by transforms, so one configuration and
an animation (a `meshcat.animation.Animation` with one key frame per pose) share the code.

`running_visualizer` starts meshcat's zmq server as a subprocess and always stops it again,
so a viewer session leaves no process behind.
"""

from __future__ import annotations

import base64
import contextlib
import io
import signal
import subprocess
import threading
from collections.abc import Iterator
from dataclasses import dataclass

import meshcat
import meshcat.animation
import meshcat.geometry as g
import numpy as np
import umsgpack
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from hexa_pin.errors import Terminated
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.kinematics import LegState

Array = NDArray[np.float64]

#: Colours (0xRRGGBB). The rods' orange is what the browser test looks for in a screenshot.
ROD_COLOUR = 0xE8620C
ARM_COLOUR = 0x2F5FD0
PLATFORM_COLOUR = 0x3AA655
BASE_COLOUR = 0x8C8C96
JOINT_COLOUR = 0x202020
BOX_COLOUR = 0x606060

#: Seconds to wait for the server to exit after SIGTERM before killing it.
SERVER_STOP_TIMEOUT = 5.0

_Y = np.array([0.0, 1.0, 0.0])


def _segment_transform(a: Array, b: Array) -> Array:
    """4x4 taking meshcat's cylinder (axis y, centred) onto the segment a -> b."""
    d = b - a
    rot, _ = Rotation.align_vectors(d[None, :], _Y[None, :])
    T = np.eye(4)
    T[:3, :3] = rot.as_matrix()
    T[:3, 3] = 0.5 * (a + b)
    return T


def _translation(p: Array) -> Array:
    T = np.eye(4)
    T[:3, 3] = p
    return T


def _disc_transform(centre: Array, rotation: Array) -> Array:
    """A disc (meshcat cylinder along y) lying in the plane normal to rotation's z axis."""
    T = np.eye(4)
    T[:3, :3] = rotation @ Rotation.from_euler("x", 90, degrees=True).as_matrix()
    T[:3, 3] = centre
    return T


def _material(colour: int, opacity: float = 1.0) -> g.MeshLambertMaterial:
    return g.MeshLambertMaterial(color=colour, opacity=opacity, transparent=opacity < 1.0)


def colour_of(value: float, vmin: float = 0.0, vmax: float = 1.0) -> int:
    """0xRRGGBB of `value` on matplotlib's viridis between vmin and vmax."""
    from matplotlib import colormaps

    t = float(np.clip((value - vmin) / (vmax - vmin), 0.0, 1.0)) if vmax > vmin else 0.5
    r, gr, b, _ = colormaps["viridis"](t)
    return (int(r * 255) << 16) | (int(gr * 255) << 8) | int(b * 255)


@dataclass(frozen=True)
class Pose:
    """What the scene needs of one configuration [m]: joints B, U, P (6, 3) and the platform."""

    U: Array
    P: Array
    position: Array
    rotation: Array


def poses_from_state(state: LegState, positions: Array) -> list[Pose]:
    """One `Pose` per pose of a batched leg state (leading axis = poses)."""
    U = state.U.reshape(-1, 6, 3)
    P = state.P.reshape(-1, 6, 3)
    R = np.broadcast_to(state.rotation, (*state.theta.shape[:-1], 3, 3)).reshape(-1, 3, 3)
    x = np.asarray(positions, float).reshape(-1, 3)
    return [Pose(U[k], P[k], x[k], R[k]) for k in range(x.shape[0])]


class HexaScene:
    """The robot's meshcat objects under `vis["hexa"]`, the workspace's under `vis["workspace"]`."""

    def __init__(self, vis: meshcat.Visualizer, design: Design, unit: bool = False) -> None:
        """With `unit`, links are 1 m long and plates 1 m in radius, to be scaled by the
        transforms of whichever design is shown (the explorer page does that); only the link
        radius and plate thickness are the design's."""
        self.vis = vis
        self.design = design
        self.root = vis["hexa"]
        r = design.link_radius
        t = design.plate_thickness
        l1, l2, r_B, r_P = (1.0,) * 4 if unit else (design.l1, design.l2, design.r_B, design.r_P)
        root = self.root
        root["base"].set_object(g.Cylinder(t, r_B), _material(BASE_COLOUR))
        root["base"].set_transform(_disc_transform(np.array([0, 0, -t / 2]), np.eye(3)))
        for i, b in enumerate(design.base_points):
            k = i + 1
            root[f"hinge_{k}"].set_object(g.Sphere(1.6 * r), _material(JOINT_COLOUR))
            root[f"hinge_{k}"].set_transform(_translation(b))
            root[f"arm_{k}"].set_object(g.Cylinder(l1, r), _material(ARM_COLOUR))
            root[f"rod_{k}"].set_object(g.Cylinder(l2, 0.7 * r), _material(ROD_COLOUR))
            root[f"ujoint_{k}"].set_object(g.Sphere(1.3 * r), _material(JOINT_COLOUR))
            root[f"sjoint_{k}"].set_object(g.Sphere(1.1 * r), _material(JOINT_COLOUR))
        root["platform"].set_object(g.Cylinder(t, r_P), _material(PLATFORM_COLOUR))

    def _transforms(self, pose: Pose) -> Iterator[tuple[str, Array]]:
        for i, b in enumerate(self.design.base_points):
            k = i + 1
            yield f"arm_{k}", _segment_transform(b, pose.U[i])
            yield f"rod_{k}", _segment_transform(pose.U[i], pose.P[i])
            yield f"ujoint_{k}", _translation(pose.U[i])
            yield f"sjoint_{k}", _translation(pose.P[i])
        yield "platform", _disc_transform(pose.position, pose.rotation)

    def show(self, pose: Pose) -> None:
        for name, T in self._transforms(pose):
            self.root[name].set_transform(T)

    def animate(self, poses: list[Pose], fps: int = 30) -> None:
        """Show the first pose and play all of them as a looping animation."""
        self.show(poses[0])
        anim = meshcat.animation.Animation(default_framerate=fps)
        for k, pose in enumerate(poses):
            with anim.at_frame(self.vis, k) as frame:
                for name, T in self._transforms(pose):
                    frame["hexa"][name].set_transform(T)
        self.vis.set_animation(anim, play=True, repetitions=0)

    def frame_camera(self, target: Array, distance: float) -> None:
        """Aim meshcat's default camera at `target` from `distance` [m], a little above."""
        self.vis["/Cameras/default"].set_transform(_translation(np.asarray(target, float)))
        # the camera's own frame is y-up; this puts it in front (+x), to the side and above
        eye = distance * np.array([0.8, 0.45, 0.4]) / np.linalg.norm([0.8, 0.45, 0.4])
        self.vis["/Cameras/default/rotated/<object>"].set_property("position", eye.tolist())
        self.vis["/Grid"].set_property("visible", False)  # seen edge-on it hides the base

    def frame_workspace(self, lower: Array, upper: Array) -> None:
        """The camera on the whole robot and its workspace box, from a little above: aimed at
        mid-height, far enough for the base's hinges and the box to fit a pane of a page."""
        centre = (np.asarray(lower, float) + np.asarray(upper, float)) / 2.0
        reach = self.design.r_B + self.design.l1
        self.frame_camera(np.array([0.0, 0.0, 0.45 * centre[2]]), 1.9 * reach)

    def colour_platform(self, colour: int) -> None:
        self.root["platform"].set_object(
            g.Cylinder(self.design.plate_thickness, self.design.r_P), _material(colour)
        )

    def draw_box(self, lower: Array, upper: Array) -> None:
        """The workspace box's twelve edges as line segments."""
        lo, hi = np.asarray(lower, float), np.asarray(upper, float)
        corners = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)])
        edges = [(a, b) for a in range(8) for b in range(a + 1, 8)
                 if np.sum(corners[a] != corners[b]) == 1]
        pts = np.array([lo + (hi - lo) * corners[i] for e in edges for i in e]).T
        self.vis["workspace"]["box"].set_object(
            g.LineSegments(g.PointsGeometry(pts), g.LineBasicMaterial(color=BOX_COLOUR))
        )

    def draw_points(self, name: str, points: Array, values: Array, size: float = 0.006) -> None:
        """Points coloured by `values` on viridis over [0, max(values)]."""
        vmax = float(np.max(values)) if np.max(values) > 0 else 1.0
        cols = np.array([[(c >> s) & 0xFF for s in (16, 8, 0)] for c in
                         (colour_of(v, 0.0, vmax) for v in values)], float).T / 255.0
        self.vis["workspace"][name].set_object(
            g.PointsGeometry(np.asarray(points, float).T, color=cols),
            g.PointsMaterial(size=size),
        )

    def draw_surface(self, name: str, vertices: Array, faces: NDArray[np.int64],
                     colours: Array, opacity: float = 0.5) -> None:
        """A triangle mesh (vertices (V, 3) [m], faces (F, 3)) coloured per vertex (V, 3),
        RGB in [0, 1], seen through at `opacity`."""
        self.vis["workspace"][name].set_object(
            g.TriangularMeshGeometry(vertices, faces, color=colours),
            g.MeshLambertMaterial(vertexColors=True, opacity=opacity, transparent=opacity < 1.0),
        )


@dataclass
class Server:
    """A running meshcat server that this process started."""

    vis: meshcat.Visualizer
    process: subprocess.Popen[bytes]

    @property
    def url(self) -> str:
        return str(self.vis.url())

    def stop(self) -> None:
        with contextlib.suppress(Exception):
            self.vis.window.zmq_socket.close(linger=0)
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=SERVER_STOP_TIMEOUT)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        for stream in (self.process.stdout, self.process.stderr):
            if stream is not None:
                stream.close()


def _interrupt(signum: int, frame: object) -> None:
    if signum == signal.SIGTERM:  # exit 143 at the command line, as the other commands
        raise Terminated
    raise KeyboardInterrupt


@contextlib.contextmanager
def _stop_signals_interrupt() -> Iterator[None]:
    """SIGTERM (as `hexa_pin.errors.Terminated`) and SIGHUP raise KeyboardInterrupt, so
    `finally` blocks run as on Ctrl-C.

    Without it a terminated viewer would leave meshcat's server running: the server sits in
    its own session and Python's default SIGTERM action skips cleanup.
    """
    if threading.current_thread() is not threading.main_thread():
        yield  # signal handlers can only be set from the main thread
        return
    names = ("SIGTERM", "SIGHUP")
    wanted = [getattr(signal, n) for n in names if hasattr(signal, n)]
    previous = {s: signal.signal(s, _interrupt) for s in wanted}
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)


@contextlib.contextmanager
def running_visualizer() -> Iterator[Server]:
    """Start meshcat's server (a subprocess), yield it, and stop it whatever happens."""
    with _stop_signals_interrupt():
        with contextlib.redirect_stdout(io.StringIO()):  # meshcat prints the URL itself
            vis = meshcat.Visualizer()
        server = Server(vis, vis.window.server_proc)
        try:
            yield server
        finally:
            server.stop()


class _Recorder:
    """A meshcat window that keeps each command, packed as meshcat sends it, instead of
    sending it to a server."""

    def __init__(self) -> None:
        self.commands: list[bytes] = []

    def send(self, command: object) -> None:
        self.commands.append(umsgpack.packb(command.lower()))  # type: ignore[attr-defined]


def scene_commands(design: Design, lower: Array, upper: Array) -> list[str]:
    """The meshcat commands that build the robot (`HexaScene` with unit lengths, so that one
    scene serves every design of a run: the page scales the links and plates), the workspace
    box and the camera aimed at `design`, as base64 msgpack the way meshcat's own static
    pages carry them: for a viewer embedded in a page, with no meshcat server."""
    recorder = _Recorder()
    scene = HexaScene(meshcat.Visualizer(window=recorder), design, unit=True)
    scene.draw_box(lower, upper)
    scene.frame_workspace(lower, upper)
    return [base64.b64encode(c).decode("ascii") for c in recorder.commands]


def viewer_js() -> str:
    """meshcat's browser viewer (three.js and its scene tree), the script its pages load."""
    from pathlib import Path

    viewer = Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js"
    return viewer.read_text(encoding="utf-8")
