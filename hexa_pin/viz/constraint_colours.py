"""One colour per constraint, shared by the workspace's slices (matplotlib) and its surface
(meshcat), so that a constraint looks the same in both."""

from __future__ import annotations

#: 0xRRGGBB per constraint name (matplotlib's tab10 hues); USABLE_COLOUR for usable points.
CONSTRAINT_COLOURS: dict[str, int] = {
    "reach": 0xC7C7C7,
    "universal_joint": 0x9467BD,
    "spherical_joint": 0x8C564B,
    "rod_clearance": 0xE377C2,
    "arm_clearance": 0xBCBD22,
    "inv_kJ": 0x1F77B4,
    "inv_kM": 0xFF7F0E,
    "base_plane": 0x7F7F7F,
}
USABLE_COLOUR = 0x2CA02C
#: For a name not listed above.
OTHER_COLOUR = 0x17BECF


def colour(name: str) -> int:
    """The colour of a constraint."""
    return CONSTRAINT_COLOURS.get(name, OTHER_COLOUR)


def rgb(value: int) -> tuple[float, float, float]:
    """0xRRGGBB as (r, g, b) in [0, 1]."""
    return ((value >> 16 & 0xFF) / 255.0, (value >> 8 & 0xFF) / 255.0, (value & 0xFF) / 255.0)
