"""`hexa-pin reproduce`: the paper's tables and figures side by side with hexa-pin's."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from hexa_pin.commands._common import path_arg, seed_int, workers_int
from hexa_pin.errors import interruption
from hexa_pin.families.hexa.constraints import INTERFERENCE_MODES
from hexa_pin.families.hexa.design import LAYOUTS, MODES
from hexa_pin.report.reproduce import DEFAULT, FULL, QUICK, REPORT_FILE, ReproduceOptions

BOTH = "both"


def register(sub: Any) -> None:
    p = sub.add_parser(
        "reproduce",
        help="verify, run the paper's optimisation and write REPORT.md beside the paper's",
        description="Check the analytic model against Pinocchio, score the paper's Table 2 "
        "designs and design 60's workspace under each layout, working mode and model variant, "
        "run the paper's optimisation (Bees Algorithm, Table 1) for each layout and mode, "
        "checking all link pairs and only the paper's, each beside `optimize`'s default "
        "algorithm at the same budget and seed, and write REPORT.md, report.json, the runs "
        "and the figures into --out. Default budget: "
        f"{DEFAULT.evaluations} evaluations per run (minutes); --full "
        f"{FULL.evaluations} (about six minutes on two cores).",
    )
    p.add_argument("--out", type=path_arg, default=Path("report"), metavar="DIR",
                   help="report folder (default: report)")
    size = p.add_mutually_exclusive_group()
    size.add_argument("--full", action="store_true", help="paper-scale optimisation (long)")
    size.add_argument("--quick", action="store_true",
                      help="tiny grid and budget, seconds (for tests)")
    p.add_argument("--seed", type=seed_int, default=1, help="random seed (default 1)")
    p.add_argument("--layout", choices=(*LAYOUTS, BOTH), default=BOTH,
                   help="arm layouts to compare (default both)")
    p.add_argument("--mode", choices=(*MODES, BOTH), default=BOTH,
                   help="IK working modes to compare (default both)")
    p.add_argument("--interference", choices=(*INTERFERENCE_MODES, BOTH), default=BOTH,
                   help="link pairs the optimisation checks: all, the paper's, or one run "
                   "with each (default both)")
    p.add_argument("--workers", type=workers_int, default=2,
                   help="evaluation processes for the optimisation (default 2)")
    p.add_argument("--force", action="store_true", help="replace a report already in --out "
                   "(without it, an interrupted report continues)")
    p.add_argument("--quiet", action="store_true", help="no progress display")
    p.set_defaults(func=run)


class _Progress:
    """One tqdm bar per stage on stderr."""

    def __init__(self) -> None:
        self.stage = ""
        self.bar: Any = None

    def __call__(self, stage: str, done: int, total: int) -> None:
        from tqdm import tqdm

        if stage != self.stage:
            self.close()
            self.stage = stage
            self.bar = tqdm(total=total, desc=stage, file=sys.stderr, dynamic_ncols=True)
        self.bar.update(done - self.bar.n)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None


def run(args: argparse.Namespace) -> int:
    from hexa_pin.report.reproduce import check_out_dir, reproduce

    preset = FULL if args.full else QUICK if args.quick else DEFAULT
    layouts = LAYOUTS if args.layout == BOTH else (args.layout,)
    modes = MODES if args.mode == BOTH else (args.mode,)
    opts = ReproduceOptions(
        preset=preset, seed=args.seed,
        layout_modes=tuple((lay, m) for lay in layouts for m in modes),
        interferences=INTERFERENCE_MODES if args.interference == BOTH else (args.interference,),
        workers=args.workers, force=args.force,
    )
    check_out_dir(args.out, opts)
    progress = _Progress() if not args.quiet and sys.stderr.isatty() else None
    try:
        doc = reproduce(args.out, opts, progress)
    except KeyboardInterrupt as exc:
        if progress is not None:
            progress.close()
        status, word = interruption(exc)
        print(f"hexa-pin reproduce: {word}; {args.out} keeps its finished runs and the "
              "last checkpoint of the one under way: the same command again continues it",
              file=sys.stderr)
        return status
    finally:
        if progress is not None:
            progress.close()
    total = doc["wall_time_s"]["total"]
    held = sum(bool(c["holds"]) for v in doc["checks"].values() for c in v["values"]["baseline"])
    count = sum(len(v["values"]["baseline"]) for v in doc["checks"].values())
    print(f"{args.out / REPORT_FILE}: {held} of {count} of the paper's statements reproduced "
          f"with the project defaults ({len(doc['checks'])} layout-mode(s)); verification "
          f"{'passed' if doc['verify']['passed'] else 'FAILED'}; {total:.0f} s")
    return 0 if doc["verify"]["passed"] else 1


__all__ = ["QUICK", "register", "run"]
