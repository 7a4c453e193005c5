"""`hexa-pin cycle`: the minimum cycle time and picks per minute of a design on a task."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from hexa_pin.commands._common import add_design_args, check_suffix, int_at_least, print_json
from hexa_pin.commands._run_design import add_run_args, design_from_run_or_args


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg,unused-ignore]
    from hexa_pin.cycle.task import shipped_tasks
    from hexa_pin.cycle.timing import DEFAULT_GRID

    p = sub.add_parser(
        "cycle",
        help="minimum cycle time and picks per minute of a design on a task",
        description="Time-optimal motion of the platform along the task's path (TOPP-RA) "
        "under the motors' peak torque and speed (and RMS torque, if the task gives one), "
        "with the full dynamics: inertia, velocity terms, gravity and payload. Prints the "
        "cycle time, picks per minute, which limit binds where along the path, and every "
        "motor's peak and RMS torque and peak speed. A design that cannot do the cycle "
        "(path out of reach, a singularity on it, gravity beyond the peak torque) is one "
        "line naming why, exit 2.",
    )
    add_design_args(p)
    add_run_args(p)
    p.add_argument("--task", type=Path, default=None, metavar="NAME|FILE",
                   help=f"a shipped task by name ({', '.join(shipped_tasks())}; standard: the "
                   "standard cycle, paper_cube: the same scaled into the paper's cube) or a "
                   "task file (YAML); default with --from: the task the run optimised the "
                   "cycle time on")
    p.add_argument("--grid", type=int_at_least(2), default=DEFAULT_GRID, metavar="N",
                   help=f"solver grid intervals along the path (default {DEFAULT_GRID})")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", type=Path, metavar="FILE.png",
                   help="write s(t), the torques and speeds against their limits (.png, "
                   ".svg or .pdf)")
    p.add_argument("--force", action="store_true", help="replace an existing --plot file")
    p.set_defaults(func=run)


def summary(result: Any, task: Any, design: Any) -> dict[str, Any]:
    """The JSON object of `--json` (units in the key names)."""
    return {
        "gamma": list(design.gamma),
        "layout": design.layout,
        "mode": design.mode,
        "task": task.name,
        "cycle_time": result.cycle_time,
        "picks_per_minute": result.picks_per_minute,
        "move_time": result.move_time,
        "time_scale": result.time_scale,
        "peak_torque_Nm": result.peak_torque.tolist(),
        "rms_torque_Nm": result.rms_torque.tolist(),
        "peak_speed_rad_s": result.peak_speed.tolist(),
        "limits": {"peak_torque_Nm": task.motor.peak_torque_Nm,
                   "max_speed_rad_s": task.motor.max_speed_rad_s,
                   "rms_torque_Nm": task.motor.rms_torque_Nm},
        "binding": [{"limit": s.limit, "motors": list(s.motors), "s0_m": s.s0, "s1_m": s.s1,
                     "t0_s": s.t0, "t1_s": s.t1} for s in result.segments],
        "grid": len(result.s) - 1,
        "ik_dynamics_ms": result.ik_dynamics_ms,
        "solver_ms": result.solver_ms,
    }


def _run_task(args: argparse.Namespace) -> Any:
    """The task stored in the `--from` run (one that optimised the cycle time)."""
    from hexa_pin.errors import InvalidInputError

    if args.run is not None:
        from hexa_pin.cycle.timing import checked_task
        from hexa_pin.optim.folder import load_config

        stored = load_config(args.run).task
        if stored is not None:
            return checked_task(stored, f"the task of {args.run}")
        raise InvalidInputError(f"--from {args.run}: the run has no task; give --task NAME or FILE")
    from hexa_pin.cycle.task import shipped_tasks

    raise InvalidInputError(f"give --task NAME or FILE (shipped: {', '.join(shipped_tasks())})")


def run(args: argparse.Namespace) -> int:
    from hexa_pin.cycle.task import load_task
    from hexa_pin.cycle.timing import cycle_time
    from hexa_pin.errors import HexaPinError

    task = load_task(args.task) if args.task is not None else _run_task(args)
    design = design_from_run_or_args(args)
    if args.plot is not None:  # refuse a bad output before the work
        from hexa_pin.io.files import check_output_path
        from hexa_pin.viz.cycle_plot import PLOT_FORMATS

        check_output_path(args.plot, args.force, "--plot")
        check_suffix(args.plot, "--plot", tuple(f".{f}" for f in PLOT_FORMATS))
    result = cycle_time(design, task, grid=args.grid)
    if not result.feasible:
        where = args.task.name if args.task is not None else f"the task of {args.run}"
        raise HexaPinError(f"the design cannot do the cycle of {where}: {result.reason}")
    if args.plot is not None:
        from hexa_pin.viz.cycle_plot import cycle_figure, write_cycle_figure

        write_cycle_figure(cycle_figure(result, task), args.plot, args.force)
    if args.json:
        print_json(summary(result, task, design))
        return 0
    _print_table(result, task, design)
    if args.plot is not None:
        print(f"plot    -> {args.plot}")
    return 0


def _print_table(result: Any, task: Any, design: Any) -> None:
    m = task.motor
    print(f"design  gamma={list(design.gamma)}  layout={design.layout}  mode={design.mode}")
    print(f"task    {task.name or '(unnamed)'}")
    rms = f", RMS {m.rms_torque_Nm:g} N m" if m.rms_torque_Nm is not None else ""
    print(f"motors  peak {m.peak_torque_Nm:g} N m, {m.max_speed_rad_s:g} rad/s{rms}, "
          f"rotor {m.rotor_inertia_kg_m2:g} kg m^2; payload {task.payload.mass_kg:g} kg")
    legs = "there and back" if task.path.back else "one way"
    slowed = f", slowed x{result.time_scale:.4f} for the RMS limit" \
        if result.time_scale > 1.0 else ""
    print(f"cycle   {result.cycle_time:.4f} s ({legs}, {result.move_time:.4f} s each way"
          f"{slowed})  ->  {result.picks_per_minute:.1f} picks/min")
    print("motor   peak torque [N m]   RMS torque [N m]   peak speed [rad/s]")
    for i in range(6):
        print(f"  {i + 1}     {result.peak_torque[i]:>10.3f}        {result.rms_torque[i]:>10.3f}"
              f"         {result.peak_speed[i]:>10.3f}")
    print("binding limits along the way there:")
    for s in result.segments:
        motors = ",".join(str(k) for k in s.motors)
        print(f"  {s.limit:<6} motors {motors:<12} s {1e3 * s.s0:8.2f} .. {1e3 * s.s1:8.2f} mm"
              f"   t {s.t0:.4f} .. {s.t1:.4f} s")
    if not result.segments:
        print("  none")
    print(f"solver  {len(result.s) - 1} intervals; {result.ik_dynamics_ms:.1f} ms IK and "
          f"dynamics, {result.solver_ms:.1f} ms TOPP-RA")
