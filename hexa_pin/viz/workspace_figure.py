"""The usable set's slices z = const, each point coloured by the constraint failing there
(matplotlib, imported lazily; built without pyplot, as `hexa_pin.viz.figures`)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from hexa_pin.viz.constraint_colours import USABLE_COLOUR, colour, rgb

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from hexa_pin.volume.slices import Slices


def slices_figure(slices: Slices, title: str = "") -> Figure:
    """One panel per plane: usable points green, the others in the colour of the constraint
    that fails there; each panel's image carries gid `slice`."""
    from matplotlib.colors import ListedColormap
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch

    names = slices.names
    cmap = ListedColormap([rgb(USABLE_COLOUR), *(rgb(colour(n)) for n in names)])
    count = len(slices.z)
    cols = min(3, count)
    rows = math.ceil(count / cols)
    fig = Figure(figsize=(4.2 * cols, 4.0 * rows + 0.8), layout="constrained")
    axes = np.atleast_1d(fig.subplots(rows, cols, sharex=True, sharey=True, squeeze=False)).ravel()
    for ax, z, plane, share in zip(axes, slices.z, slices.code, slices.usable_fraction(),
                                   strict=False):
        ax.pcolormesh(slices.x, slices.y, plane.T + 1, cmap=cmap, vmin=-0.5,
                      vmax=len(names) + 0.5, shading="nearest", gid="slice")
        ax.set_title(f"z = {z:.3f} m ({share:.0%} usable)")
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
    for ax in axes[count:]:
        ax.set_visible(False)
    seen = sorted({int(c) for c in np.unique(slices.code) if c >= 0})
    handles = [Patch(color=rgb(USABLE_COLOUR), label="usable")]
    handles += [Patch(color=rgb(colour(names[c])), label=f"{names[c]} fails") for c in seen]
    fig.legend(handles=handles, loc="outside lower center", ncols=min(4, len(handles)),
               fontsize="small")
    note = "" if slices.orientations <= 1 else (
        f", every one of {slices.orientations} orientations (tilts up to "
        f"{slices.max_tilt_deg:g} deg)")
    fig.suptitle(title or f"usable set and the constraint failing elsewhere{note}")
    return fig
