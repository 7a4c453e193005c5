"""The figure of `hexa-pin cycle --plot`: s(t), the six torques and speeds against their
limits, the stretches where a limit binds shaded (matplotlib, imported lazily, no pyplot)."""

from __future__ import annotations

import io
from pathlib import Path
from typing import TYPE_CHECKING, Any

from hexa_pin.cycle.task import Task
from hexa_pin.cycle.timing import CycleResult
from hexa_pin.errors import InvalidInputError

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: Formats `--plot` writes, by the file's suffix.
PLOT_FORMATS: tuple[str, ...] = ("png", "svg", "pdf")
_SHADES = {"torque": "tab:red", "speed": "tab:blue", "rms": "tab:purple"}


def _shade(ax: Any, result: CycleResult, legend: bool) -> None:
    seen: set[str] = set()
    for seg in result.segments:
        label = None
        if legend and seg.limit not in seen:
            label = f"{seg.limit} limit binds"
            seen.add(seg.limit)
        t1 = seg.t1 if seg.t1 > seg.t0 else seg.t0 + 1e-4 * result.move_time
        ax.axvspan(seg.t0, t1, color=_SHADES.get(seg.limit, "grey"), alpha=0.12, lw=0,
                   label=label, gid="binding")


def cycle_figure(result: CycleResult, task: Task, title: str = "") -> Figure:
    """Three panels over the way there (the way back mirrors it in time): the path
    parameter s(t) and ṡ(t); the six motor torques with ± the peak torque; the six motor
    speeds with ± the maximum speed. Where a limit binds, the panels are shaded."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10.0, 8.5), layout="constrained")
    axes = fig.subplots(3, 1, sharex=True)
    t = result.t
    ax = axes[0]
    ax.plot(t, 1e3 * result.s, color="black", gid="s", label="s [mm]")
    ax.set_ylabel("path s [mm]")
    twin = ax.twinx()
    twin.plot(t, result.sd, color="tab:green", ls="--", gid="sd", label="ds/dt")
    twin.set_ylabel("ds/dt [m/s]", color="tab:green")
    _shade(ax, result, legend=True)
    ax.legend(loc="upper left", fontsize="small", framealpha=0.9)
    for ax, data, limit, unit, name in (
        (axes[1], result.torque, task.motor.peak_torque_Nm, "N m", "torque"),
        (axes[2], result.speed, task.motor.max_speed_rad_s, "rad/s", "speed"),
    ):
        for i in range(data.shape[1]):
            # mirror-image motors often run alike: the second of a pair dashed
            ax.plot(t, data[:, i], lw=1.2, ls="-" if i % 2 == 0 else "--",
                    label=f"motor {i + 1}", gid=f"{name}_{i + 1}")
        for sign in (1.0, -1.0):
            ax.axhline(sign * limit, color="black", ls=":", lw=1.0, gid=f"{name}_limit",
                       label=f"limit ±{limit:g} {unit}" if sign > 0 else None)
        _shade(ax, result, legend=False)
        ax.set_ylabel(f"motor {name} [{unit}]")
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="x-small")
    axes[2].set_xlabel("time t [s] (the way there)")
    heading = title or task.name
    fig.suptitle(f"{heading}\ncycle {result.cycle_time:.4f} s, "
                 f"{result.picks_per_minute:.1f} picks/min", fontsize="medium")
    return fig


def write_cycle_figure(fig: Figure, path: Path, force: bool) -> Path:
    """Write the figure to `path` (format by its suffix, one of PLOT_FORMATS) atomically,
    refusing to replace a file without `force`."""
    from hexa_pin.io.files import atomic_write_bytes, check_output_path

    path = Path(path)
    fmt = path.suffix.lower().lstrip(".")
    if fmt not in PLOT_FORMATS:
        raise InvalidInputError(f"--plot {str(path)!r}: the suffix must be one of "
                                f"{', '.join('.' + f for f in PLOT_FORMATS)}")
    check_output_path(path, force, "--plot")
    buf = io.BytesIO()
    metadata = {"svg": {"Date": None}, "png": {"Software": None}}.get(fmt, {})
    fig.savefig(buf, format=fmt, dpi=120, metadata=metadata)
    try:
        atomic_write_bytes(path, buf.getvalue())
    except OSError as exc:
        raise InvalidInputError(f"--plot {str(path)!r}: cannot write ({exc.strerror})") from None
    return path


def plotted(fig: Figure, gid: str) -> int:
    """How many artists carry `gid` (for tests)."""
    return sum(1 for ax in fig.axes for a in [*ax.lines, *ax.patches, *ax.collections]
               if a.get_gid() == gid)

