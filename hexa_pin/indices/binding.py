"""Which constraint binds a design: its margins put on one scale.

Margins come in different units (reach is dimensionless, joint angles [rad], clearances [m],
the singularity limits are index values), so the smallest raw margin says nothing. Each one
is divided by the size of what it is measured against, which makes them fractions of their
allowed room: the binding constraint is the one with the least room left (or the most
violated, when some fail).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from hexa_pin.indices.settings import IndexSettings


def margin_scales(settings: IndexSettings) -> dict[str, float]:
    """The size each margin is measured against, by constraint name (same units as it).

    reach: 1 (its margin 1 - |c|/sqrt(a²+b²) is at most 1); joint angles: the width of the
    allowed range, π minus the limit [rad]; clearances: the link diameter they must keep
    [m]; 1/k_J and 1/k_M: the room above their limit, 1 minus the limit.
    """
    lim = settings.limits
    diameter = 2.0 * settings.link_radius
    return {
        "reach": 1.0,
        "universal_joint": math.pi - math.radians(lim.universal_min_deg),
        "spherical_joint": math.pi - math.radians(lim.spherical_min_deg),
        "rod_clearance": diameter,
        "arm_clearance": diameter,
        "inv_kJ": 1.0 - lim.min_inv_kJ,
        "inv_kM": 1.0 - lim.min_inv_kM,
    }


def relative_margins(margins: Mapping[str, float], settings: IndexSettings) -> dict[str, float]:
    """Each margin (>= 0 holds) as a fraction of its scale (`margin_scales`): comparable."""
    scales = margin_scales(settings)
    # a zero-width range (limit at 180 deg, or 1/k limit 1) leaves no room: the raw margin
    return {k: v / scales[k] if scales.get(k, 0.0) > 0.0 else v for k, v in margins.items()}


def binding_constraint(margins: Mapping[str, float], settings: IndexSettings) -> str:
    """The constraint with the least room left (the most violated if any fails); '' if none.

    Args:
        margins: worst margin of each constraint over the workspace (>= 0 holds), as in
            `GlobalIndices.margins` or a `BatchEvaluation` row.
        settings: the limits and link radius the margins were computed with.
    """
    rel = relative_margins(margins, settings)
    return min(rel, key=lambda k: rel[k]) if rel else ""
