"""What the design explorer shows, as JSON-ready dicts: the front, one design, a live re-score.

Kept apart from the page (`explorer_page`) and the server (`explorer_server`): the static page
embeds these dicts for every design of the front, the live server answers them on request.
Nothing here imports meshcat or a web framework: the page builds one meshcat scene per run
(`meshcat_scene.scene_commands`, links of unit length) and draws a design from its sizes
(`dims`: plate radii and thickness [m]) and base hinges B (6, 3). A pose goes to the page as its
joints (`pose_joints`); the page turns them into meshcat transforms, scaled, as
`meshcat_scene.HexaScene` does in Python.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexa_pin.errors import HexaPinError, InvalidInputError, ModelFileError
from hexa_pin.families.hexa import paper
from hexa_pin.families.hexa.design import GAMMA_NAMES, GAMMA_UNITS, Design
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.kinematics import leg_state, require_regular, rotation_from_rpy_deg
from hexa_pin.indices import IndexSettings, evaluate_gammas, global_indices
from hexa_pin.indices.binding import binding_constraint, relative_margins
from hexa_pin.indices.maps import MAP_GRID, plane_maps
from hexa_pin.io.files import jsonable
from hexa_pin.io.inputs import MAX_TEXT_BYTES, read_text
from hexa_pin.optim.objectives import objective
from hexa_pin.optim.results import ParetoFront

Array = NDArray[np.float64]

#: Decimals of the map values sent to the page: a colour map shows three at most, and six
#: keep a design's maps near 27 kB of JSON (3 MB for a 120-design static page).
MAP_DECIMALS = 6
#: Largest platform tilt a pose slider offers [deg] when the run has no tilts of its own.
POSE_TILT_DEG = 15.0


@dataclass(frozen=True)
class ExplorerRun:
    """A run as the explorer needs it.

    front: the run's Pareto front, None when it holds no designs (the page says so);
    settings: how the run scored designs; lower, upper: the run's γ bounds (user units);
    sweep: (N, 3) platform positions [m] the scene animates through (the workspace box);
    task: a `hexa_pin.cycle.task.Task` whose cycle time each design shows, or None;
    objectives: the run's (`hexa-pin optimize --objectives`), the front drawn in the first two.
    """

    run_dir: Path
    front: ParetoFront | None
    settings: IndexSettings
    lower: Array
    upper: Array
    sweep: Array
    task: Any = None  # a hexa_pin.cycle.task.Task: its cycle time is shown too
    objectives: tuple[str, ...] = ("eta_J", "eta_M")  # the front's axes: the first two
    measurement: Any = None  # the run's volume / cycle settings (RunConfig.measurement)

    @property
    def eta_axes(self) -> bool:
        """The front is drawn in (η_J, η_M): a slider's live η can be placed on it."""
        return self.objectives[:2] == ("eta_J", "eta_M")

    @property
    def box(self) -> tuple[Array, Array]:
        """The workspace box's corners [m]."""
        return self.settings.workspace().bounds

    @property
    def paper_problem(self) -> bool:
        """The paper's problem: its γ ranges (eq. 65) over its cube, so Table 2 applies."""
        return (self.settings.box is None and np.allclose(self.lower, paper.PAPER_LOWER)
                and np.allclose(self.upper, paper.PAPER_UPPER))

    def design(self, gamma: Any) -> Design:
        """A design of this run's layout, mode and physical data; InvalidDesignError if γ is
        none."""
        return self.settings.design(gamma)

    def ranked(self, rank: int) -> Design:
        """Design `rank` (1-based) of the front; InvalidInputError outside it."""
        n = 0 if self.front is None else len(self.front)
        if self.front is None or not 1 <= rank <= n:
            raise InvalidInputError(f"rank {rank} is outside the front (ranks 1..{n})")
        return self.front.designs[rank - 1]


def open_run(run_dir: Path, sweep: Callable[[Array, Array], Array],
             task: Any = None) -> ExplorerRun:
    """Read a run folder; ModelFileError (one line) if it is not a run hexa-pin can score.

    sweep(lower, upper) gives the platform positions (N, 3) [m] to animate through the
    workspace box of corners lower, upper. `task` defaults to the run's own (a run that
    optimised the cycle time).
    """
    from hexa_pin.optim.folder import PARETO_FILE, load_config, pareto_header
    from hexa_pin.optim.results import load_pareto

    run_dir = Path(run_dir)
    config = load_config(run_dir)
    settings = config.build_settings()
    if not isinstance(settings, IndexSettings):
        raise ModelFileError(f"{run_dir} was scored by {config.evaluator}; the explorer needs "
                             "hexa-pin's own indices")
    if task is None and config.task is not None:
        from hexa_pin.cycle.timing import checked_task

        task = checked_task(config.task, f"the task of {run_dir}")
    try:
        rows = read_text(run_dir / PARETO_FILE, PARETO_FILE, MAX_TEXT_BYTES).splitlines()
    except (OSError, ModelFileError):
        rows = []  # load_pareto names what is wrong
    empty = len(rows) == 1 and tuple(rows[0].split(",")) == pareto_header(config.objectives)
    front = None if empty else load_pareto(run_dir)
    path = np.asarray(sweep(*settings.workspace().bounds), float)
    return ExplorerRun(run_dir, front, settings, np.asarray(config.lower, float),
                       np.asarray(config.upper, float), path, task, config.objectives,
                       dict(config.measurement))


def front_data(run: ExplorerRun) -> dict[str, Any]:
    """The front's points and what the page's sliders range over."""
    s = run.settings
    lower, upper = run.box
    tilt = s.max_tilt_deg or POSE_TILT_DEG
    out: dict[str, Any] = {
        "run": str(run.run_dir),
        "layout": s.layout,
        "mode": s.mode,
        "objectives": list(run.objectives),
        "axis_titles": [objective(n).label for n in run.objectives[:2]],
        "eta_axes": run.eta_axes,
        "gamma_names": list(GAMMA_NAMES),
        "gamma_units": list(GAMMA_UNITS),
        "gamma_lower": run.lower.tolist(),
        "gamma_upper": run.upper.tolist(),
        "pose_names": ["x", "y", "z", "roll", "pitch", "yaw"],
        "pose_units": ["m", "m", "m", "deg", "deg", "deg"],
        "pose_lower": [*lower.tolist(), -tilt, -tilt, -tilt],
        "pose_upper": [*upper.tolist(), tilt, tilt, tilt],
        "pose_centre": [*((lower + upper) / 2.0).tolist(), 0.0, 0.0, 0.0],
        "points": [],
        "paper_table2": None,
        "motion": "play the task's cycle" if run.task is not None else "sweep the workspace",
    }
    if run.front is not None:
        f = run.front
        out["points"] = [
            {"rank": k + 1, "gamma": f.gammas[k].tolist(),
             **{n: float(v) for n, v in zip(f.objectives, f.values[k], strict=True)},
             "xy": [float(v) for v in f.values[k, :2]]}
            for k in range(len(f))
        ]
    if run.paper_problem and run.eta_axes:
        out["paper_table2"] = [
            {"rank": r.rank, "gamma": list(r.gamma), "eta_J": r.eta_J, "eta_M": r.eta_M}
            for r in paper.TABLE2
        ]
    return out


#: Decimals of the joint positions [m] sent to the page: a micrometre, far below a pixel.
JOINT_DECIMALS = 6


def pose_joints(design: Design, positions: Array, rotations: Array | None = None
                ) -> list[dict[str, Any] | None]:
    """The moving joints of each pose (N positions [m], rotations (N, 3, 3) or None): U, P
    (6, 3), x (3,), R (3, 3) as lists; None for a pose the design does not reach. The base
    hinges, fixed, are the design's `base_points`."""
    geom = Geometry.of(design)
    state = leg_state(geom, positions, rotations)
    R = np.broadcast_to(state.rotation, (len(positions), 3, 3))

    def r(a: Array) -> Any:
        return np.round(a, JOINT_DECIMALS).tolist()

    return [
        {"U": r(state.U[k]), "P": r(state.P[k]), "x": r(positions[k]), "R": R[k].tolist()}
        if state.reachable[k] else None
        for k in range(len(positions))
    ]


def _maps(design: Design, settings: IndexSettings, backend: str) -> dict[str, Any]:
    m = plane_maps(design, settings, MAP_GRID, backend=backend)
    # planes as heatmaps want them: rows along y, (3, n_y, n_x)
    return {"z": m.z.tolist(), "x": m.x.tolist(), "y": m.y.tolist(),
            "inv_kJ": np.round(np.swapaxes(m.inv_kJ, 1, 2), MAP_DECIMALS).tolist(),
            "inv_kM": np.round(np.swapaxes(m.inv_kM, 1, 2), MAP_DECIMALS).tolist(),
            "note": m.orientation_note}


def extras(design: Design, task: Any = None, settings: IndexSettings | None = None
           ) -> dict[str, Any]:
    """Scores beyond the indices: the usable and reachable workspace volumes [m³] and the
    largest cube's side [m] at the optimiser's coarse setting (`hexa_pin.workspace_volume`,
    `COARSE_STEPS`), and with a task (`hexa_pin.cycle.task.Task`) the design's minimum cycle time
    on it [s] and picks per minute (`hexa_pin.cycle_time`; an infeasible design says why)."""
    from hexa_pin.volume import COARSE_STEPS, workspace_volume

    room = workspace_volume(design, settings, steps=COARSE_STEPS, scan=False)
    out: dict[str, Any] = {"usable_volume_m3": room.usable_volume,
                           "reachable_volume_m3": room.reachable_volume,
                           "box_side_m": room.box_side}
    if task is not None:
        from hexa_pin.cycle.timing import cycle_time

        result = cycle_time(design, task)
        if result.feasible:
            out["cycle_time_s"] = float(result.cycle_time)
            out["picks_per_minute"] = float(result.picks_per_minute)
        else:
            out["cycle_time_s"] = f"infeasible: {result.reason}"
    return out


def dims(design: Design) -> dict[str, Any]:
    """What the page scales its unit scene by: r_B, r_P [m], the plate thickness t [m] and
    the hinges B (6, 3)."""
    return {"r_B": design.r_B, "r_P": design.r_P, "t": design.plate_thickness,
            "B": design.base_points.tolist()}


def design_panel(run: ExplorerRun, rank: int) -> dict[str, Any]:
    """Everything the page shows of front design `rank`: its scores exactly as
    `hexa-pin indices --from RUN --rank K --json` prints them (`summary`), the binding
    constraint, its plane maps, its sizes (`dims`) and its joints along the sweep."""
    design = run.ranked(rank)
    scores = global_indices(design, settings=run.settings)
    summary = jsonable(scores.summary())
    return {
        "rank": rank,
        "gamma": [float(v) for v in run.front.gammas[rank - 1]] if run.front else [],
        "summary": summary,
        "binding": binding_constraint(scores.margins, run.settings),
        "relative": jsonable(relative_margins(scores.margins, run.settings)),
        "maps": _maps(design, run.settings, "numpy"),
        "dims": dims(design),
        "sweep": pose_joints(design, run.sweep),
        "extras": extras(design, run.task, run.settings),
    }


def _parse(values: Any, n: int, what: str) -> Array:
    try:
        out = np.asarray(values, dtype=float).ravel()
    except (TypeError, ValueError):
        raise InvalidInputError(f"{what} must be {n} numbers, got {values!r}") from None
    if out.size != n or not np.all(np.isfinite(out)):
        raise InvalidInputError(f"{what} must be {n} finite numbers, got {values!r}")
    return out


def live_score(run: ExplorerRun, gamma: Any, pose: Any) -> dict[str, Any]:
    """Re-score γ over the run's workspace on the compiled kernel and place the platform at
    `pose` (x, y, z [m], roll, pitch, yaw [deg]): what a slider move shows.

    Returns a dict with the global indices, margins, failing and binding constraints, the
    local 1/k at the pose and the joints (None when the pose cannot be drawn: `pose_error`
    says why; the maps come apart, `live_maps`, as they take longer); a γ that is no design
    at all gives `design_error` and nothing else. `server_ms` is the time this took.
    """
    start = time.perf_counter()
    g, p = _parse(gamma, 5, "gamma"), _parse(pose, 6, "pose")
    try:
        design = run.design(g)
    except HexaPinError as exc:
        return {"gamma": g.tolist(), "design_error": str(exc),
                "server_ms": 1e3 * (time.perf_counter() - start)}
    s = run.settings
    ev = evaluate_gammas(g[None, :], s)
    margins = {k: float(v) for k, v in zip(ev.constraint_names, ev.margins[0], strict=True)}
    rotation = rotation_from_rpy_deg(p[3:])
    joints, pose_error, local = None, "", {}
    geom = Geometry.of(design)
    state = leg_state(geom, p[None, :3], rotation)
    try:
        require_regular(state, geom, p[None, :3])
        joints = pose_joints(design, p[None, :3], rotation[None])[0]
        from hexa_pin.indices.fast import fast_local

        kJ, kM, _ = fast_local(s.geometry(g[None, :]), p[None, :3], rotation[None], s)
        local = {"inv_kJ": float(kJ[0, 0]), "inv_kM": float(kM[0, 0])}
    except HexaPinError as exc:
        pose_error = str(exc).replace("pose #0 at", "the pose")
    return {
        "gamma": g.tolist(),
        "pose": p.tolist(),
        "xy": _front_xy(run, g, ev),
        "eta_J": float(ev.eta_J[0]),
        "eta_M": float(ev.eta_M[0]),
        "margins": margins,
        "feasible": bool(ev.feasible[0]),
        "failing": [k for k, v in margins.items() if v < 0.0],
        "binding": binding_constraint(margins, s),
        "relative": relative_margins(margins, s),
        "local": local,
        "dims": dims(design),
        "joints": joints,
        "pose_error": pose_error,
        "server_ms": 1e3 * (time.perf_counter() - start),
    }


def _front_xy(run: ExplorerRun, gamma: Array, ev: Any) -> list[float] | None:
    """Where γ goes on the front's axes: its values of the run's first two objectives, as
    the optimiser measures them (`evaluate_objectives`); None where it would leave them
    unmeasured (a design failing the paper's constraints)."""
    if run.eta_axes:
        return [float(ev.eta_J[0]), float(ev.eta_M[0])]
    from hexa_pin.optim.objectives import ObjectiveSettings, evaluate_objectives

    axes = run.objectives[:2]
    task = run.task if "cycle_time" in axes else None
    spec = ObjectiveSettings(evaluate_gammas, run.settings, axes, (), task,
                             **(run.measurement or {}))
    values = evaluate_objectives(gamma[None, :], spec).values[0]
    return None if np.isnan(values).any() else [float(v) for v in values]


def live_maps(run: ExplorerRun, gamma: Any) -> dict[str, Any]:
    """The plane maps of γ on the compiled kernel (a slider's design, once the sliders rest);
    `design_error` if γ is no design."""
    try:
        design = run.design(_parse(gamma, 5, "gamma"))
    except HexaPinError as exc:
        return {"design_error": str(exc)}
    return {"maps": _maps(design, run.settings, "numba")}
