"""`hexa_pin.families.hexa.workspace`: the paper's cube, its grid and cap, its tilts."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.workspace import MAX_POSES, Workspace

#: The workspace's Ry(b) Rx(a) and scipy's Euler rotation from the same angles in degrees:
#: a few ulps of entries of at most 1; a tilt by the wrong angle differs by ~1e-2.
TILT_MATRIX_TOL = 1e-15


def test_workspace_grid_and_cap():
    ws = Workspace.paper_cube(11)
    assert ws.size == 1331 and ws.grid == (11, 11, 11)
    assert ws.positions[:, 2].min() == 0.25 and ws.positions[:, 2].max() == 0.35
    assert np.isclose(ws.positions[:, 0].max(), 0.05)
    n = round(MAX_POSES ** (1 / 3)) + 2
    with pytest.raises(InvalidInputError, match="over the cap"):
        Workspace.paper_cube(n)
    tilted = Workspace.paper_cube(2, max_tilt_deg=5, tilt_steps=3)
    assert tilted.size == 8 * 9
    # each of the 8 positions at the 9 tilts R = Ry(b) Rx(a), a, b in {-5, 0, 5} deg, built
    # here by scipy as intrinsic Y-X Euler angles
    grid = [(b, a) for b in (-5, 0, 5) for a in (-5, 0, 5)]
    tilts = Rotation.from_euler("YX", grid, degrees=True).as_matrix()
    match = np.abs(tilted.rotations[:, None] - tilts[None]).max(axis=(-2, -1)) <= TILT_MATRIX_TOL
    assert np.all(match.sum(axis=1) == 1) and np.all(match.sum(axis=0) == 8)
