"""The usable set's boundary surface in meshcat beside the robot, coloured by the constraint
that bounds it there (the colours of `hexa_pin.viz.constraint_colours`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from hexa_pin.viz.constraint_colours import colour, rgb

if TYPE_CHECKING:
    from hexa_pin.viz.meshcat_scene import HexaScene
    from hexa_pin.volume import WorkspaceVolume

Array = NDArray[np.float64]

#: How much of the surface shows: enough to see its shape, little enough to see the robot.
SURFACE_OPACITY = 0.45


def draw_usable_surface(scene: HexaScene, result: WorkspaceVolume) -> None:
    """Draw `result`'s usable surface (nothing when the set is empty)."""
    surface = result.surface
    if surface.faces.size == 0:
        return
    colours = np.array([rgb(colour(surface.names[int(c)])) for c in surface.code])
    scene.draw_surface("usable", surface.vertices, surface.faces, colours, SURFACE_OPACITY)


def pose_inside(result: WorkspaceVolume) -> Array:
    """A platform position to show the robot at: the largest box's centre, else the paper's
    cube's centre."""
    from hexa_pin.families.hexa.paper import PAPER_CENTER

    if result.usable_volume > 0.0 and np.all(np.isfinite(result.box_center)):
        return np.asarray(result.box_center, float)
    return np.asarray(PAPER_CENTER, float)


def workspace_scene_html(result: WorkspaceVolume) -> str:
    """A self-contained static meshcat page: the robot at `pose_inside` and the surface."""
    from hexa_pin.families.hexa.geometry import Geometry
    from hexa_pin.families.hexa.kinematics import leg_state, require_regular
    from hexa_pin.viz import meshcat_scene as ms

    design = result.design
    position = pose_inside(result)[None, :]
    geom = Geometry.of(design)
    state = leg_state(geom, position)
    require_regular(state, geom, position)
    with ms.running_visualizer() as server:
        scene = ms.HexaScene(server.vis, design)
        scene.show(ms.poses_from_state(state, position)[0])
        draw_usable_surface(scene, result)
        scene.frame_camera(np.array([0.0, 0.0, 0.45 * float(position[0, 2])]),
                           2.8 * (design.r_B + design.l1))
        return str(server.vis.static_html())
