"""How much room a design has: the usable and reachable workspace volumes, the components of
the usable set, and the largest task box and cylinder inside it.

`field` says at each position whether it is usable (or reachable) and which constraint
decides; `lattice` is the grid and its flood fill; `surface` locates the boundary between
grid points and measures the volume it encloses; `error` bounds that volume's error from the
measurement itself; `measure` puts those together for one set;
`inscribed` finds the largest box and cylinder; `volumes` is the public entry point,
`workspace_volume`.
"""

from hexa_pin.volume.volumes import (
    COARSE_STEPS,
    DEFAULT_STEPS,
    WorkspaceVolume,
    design_bounds,
    workspace_volume,
)

__all__ = ["COARSE_STEPS", "DEFAULT_STEPS", "WorkspaceVolume", "design_bounds", "workspace_volume"]
