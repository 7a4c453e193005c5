"""The paper's figures redrawn from hexa-pin's data (matplotlib, imported lazily).

Every function returns a `matplotlib.figure.Figure` built without pyplot (no global state,
no display), so tests can read the data back from its artists: each data series carries a
`gid` (`front`, `paper_table2`, `ours_table2`, `map`, `hypervolume`). `render` makes the PNG
and SVG bytes; `save` writes them atomically.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.design import GAMMA_NAMES, GAMMA_UNITS

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from hexa_pin.indices.maps import PlaneMaps

FORMATS: tuple[str, ...] = ("png", "svg")
DPI = 120

_PARAM_LABELS = {
    "r_B": "base radius $r_B$",
    "r_P": "platform radius $r_P$",
    "theta_P": r"platform pair angle $\theta_P$",
    "l1": "arm length $l_1$",
    "l2": "rod length $l_2$",
}
#: Figure numbers of the paper for the parameter plots, in GAMMA_NAMES order.
PARAMETER_FIGURES: tuple[int, ...] = (7, 8, 9, 10, 11)
_ETA_J = r"global kinematic index $\eta_J$ [-]"
_ETA_M = r"global dynamic index $\eta_M$ [-]"
#: Axis labels of the paper's objectives (others: their `Objective.label`).
ETA_LABELS = {"eta_J": _ETA_J, "eta_M": _ETA_M}


def _figure(width: float = 6.4, height: float = 4.8) -> Figure:
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), layout="constrained")


def front_figure(
    eta_j: ArrayLike,
    eta_m: ArrayLike,
    paper_points: ArrayLike | None = None,
    ours_points: ArrayLike | None = None,
    title: str = "",
) -> Figure:
    """Fig. 6: the front (η_J, η_M); the paper's Table 2 points and, optionally, hexa-pin's
    evaluation of the same design vectors, as (k, 2) arrays."""
    fig = _figure()
    ax = fig.add_subplot()
    ej, em = np.asarray(eta_j, float), np.asarray(eta_m, float)
    plural = "" if ej.size == 1 else "s"
    ax.scatter(ej, em, s=14, color="tab:blue", label=f"hexa-pin front ({ej.size} design{plural})",
               gid="front")
    if paper_points is not None:
        p = np.atleast_2d(np.asarray(paper_points, float))
        ax.scatter(p[:, 0], p[:, 1], s=46, marker="x", color="tab:red",
                   label="the paper's Table 2", gid="paper_table2")
    if ours_points is not None:
        o = np.atleast_2d(np.asarray(ours_points, float))
        ax.scatter(o[:, 0], o[:, 1], s=40, marker="o", facecolors="none",
                   edgecolors="tab:green", label="Table 2 designs scored by hexa-pin",
                   gid="ours_table2")
    ax.set_xlabel(_ETA_J)
    ax.set_ylabel(_ETA_M)
    ax.set_title(title or "Pareto front (paper Fig. 6)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return fig


def parameter_figure(
    name: str, values: ArrayLike, *objectives: tuple[str, ArrayLike], title: str = ""
) -> Figure:
    """Figs. 7-11: one design parameter along the front against each objective, given as
    (axis label, values) pairs (the paper's: η_J and η_M)."""
    k = GAMMA_NAMES.index(name)
    unit = GAMMA_UNITS[k]
    v = np.asarray(values, float)
    fig = _figure(4.5 * len(objectives), 4.0)
    axes = np.atleast_1d(fig.subplots(1, len(objectives)))
    for ax, (label, obj) in zip(axes, objectives, strict=True):
        ax.scatter(v, np.asarray(obj, float), s=12, color="tab:blue", gid="front")
        ax.set_xlabel(f"{_PARAM_LABELS[name]} [{unit}]")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    fig.suptitle(title or f"{name} along the front (paper Fig. {PARAMETER_FIGURES[k]})")
    return fig


def objectives_figure(values: ArrayLike, labels: Sequence[str], title: str = "") -> Figure:
    """A front of K >= 2 objectives: values (N, K) with K axis labels; one panel per pair
    of objectives (one panel for two), each series of gid `front`."""
    v = np.atleast_2d(np.asarray(values, float)).reshape(-1, len(labels))
    pairs = [(i, j) for i in range(len(labels)) for j in range(i + 1, len(labels))]
    cols = min(3, len(pairs))
    rows = -(-len(pairs) // cols)
    fig = _figure(4.6 * cols, 4.0 * rows)
    axes = np.atleast_1d(fig.subplots(rows, cols, squeeze=False).ravel())
    plural = "" if len(v) == 1 else "s"
    for ax, (i, j) in zip(axes, pairs, strict=False):
        ax.scatter(v[:, i], v[:, j], s=14, color="tab:blue", gid="front",
                   label=f"hexa-pin front ({len(v)} design{plural})")
        ax.set_xlabel(labels[i])
        ax.set_ylabel(labels[j])
        ax.grid(True, alpha=0.3)
    for ax in axes[len(pairs):]:
        ax.set_visible(False)
    axes[0].legend(fontsize="small")
    fig.suptitle(title or "Pareto front")
    return fig


def map_figure(maps: PlaneMaps, index: str, title: str = "") -> Figure:
    """Figs. 12-13: a local index (`inv_kJ` or `inv_kM`) on the three planes."""
    if index not in ("inv_kJ", "inv_kM"):
        raise InvalidInputError(f"index={index!r} is not one of ('inv_kJ', 'inv_kM')")
    data = np.asarray(getattr(maps, index))
    label = "$1/k_J$ [-]" if index == "inv_kJ" else "$1/k_M$ [-]"
    fig = _figure(12.0, 4.6)
    axes = fig.subplots(1, len(maps.z), sharey=True)
    lo, hi = float(np.min(data)), float(np.max(data))
    mesh = None
    for ax, z, plane in zip(np.atleast_1d(axes), maps.z, data, strict=True):
        # plane is indexed [ix, iy]; pcolormesh wants rows along y.
        mesh = ax.pcolormesh(maps.x, maps.y, plane.T, shading="nearest", vmin=lo, vmax=hi,
                             cmap="viridis", gid="map")
        ax.set_title(f"z = {z:.2f} m")
        ax.set_xlabel("x [m]")
        ax.set_aspect("equal")
    np.atleast_1d(axes)[0].set_ylabel("y [m]")
    if mesh is not None:
        fig.colorbar(mesh, ax=list(np.atleast_1d(axes)), label=label)
    default = f"{label} on three planes (paper Fig. {12 if index == 'inv_kJ' else 13})"
    fig.suptitle((title or default) + maps.orientation_note)
    return fig


def hypervolume_figure(evaluations: ArrayLike, hypervolume: ArrayLike, title: str = "",
                       ylabel: str = r"hypervolume of the front in ($\eta_J$, $\eta_M$) [-]"
                       ) -> Figure:
    """The optimiser's hypervolume (the paper's objectives: reference η = (0, 0)) against
    evaluations; `ylabel` names the objectives it is taken in."""
    fig = _figure()
    ax = fig.add_subplot()
    ax.plot(np.asarray(evaluations, float), np.asarray(hypervolume, float), marker="o",
            markersize=3, gid="hypervolume")
    ax.set_xlabel("evaluations [-]")
    ax.set_ylabel(ylabel)
    ax.set_title(title or "Optimiser progress")
    ax.grid(True, alpha=0.3)
    return fig


def render(fig: Figure, stem: Path | str, formats: Sequence[str] = FORMATS,
           ) -> list[tuple[Path, bytes]]:
    """`stem.png` and `stem.svg` as (path, bytes), not yet written."""
    import matplotlib

    stem = Path(stem)
    out = []
    for fmt in formats:
        buf = io.BytesIO()
        # A fixed salt makes the SVG's element ids, hence the file, the same for the same data.
        with matplotlib.rc_context({"svg.hashsalt": "hexa-pin"}):
            fig.savefig(buf, format=fmt, dpi=DPI, metadata=_metadata(fmt))
        out.append((stem.with_name(f"{stem.name}.{fmt}"), buf.getvalue()))
    return out


def save(fig: Figure, stem: Path | str, formats: Sequence[str] = FORMATS) -> list[Path]:
    """Write `stem.png` and `stem.svg` atomically; the paths written."""
    from hexa_pin.io.files import atomic_write_bytes

    Path(stem).parent.mkdir(parents=True, exist_ok=True)
    out = []
    for path, data in render(fig, stem, formats):
        atomic_write_bytes(path, data)
        out.append(path)
    return out


def _metadata(fmt: str) -> dict[str, Any]:
    # No creation dates: the same data gives the same file.
    if fmt == "svg":
        return {"Date": None}
    if fmt == "png":
        return {"Software": None}
    return {}


def plotted_points(fig: Figure, gid: str) -> int:
    """How many data points the artists tagged `gid` draw (for tests and checks)."""
    total = 0
    for ax in fig.axes:
        for artist in [*ax.collections, *ax.lines]:
            if artist.get_gid() != gid:
                continue
            if hasattr(artist, "get_offsets") and gid != "map":
                total += len(artist.get_offsets())
            elif hasattr(artist, "get_xdata"):
                total += len(artist.get_xdata())
            else:
                total += int(np.asarray(artist.get_array()).size)  # type: ignore[attr-defined]
    return total
