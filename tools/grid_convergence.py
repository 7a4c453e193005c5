"""Global indices against workspace grid size: how fine must the grid be?

    python tools/grid_convergence.py [--max-grid 21] [--layout radial]

Evaluates the paper's Table 2 designs 1, 60 and 120 on n×n×n grids of the paper's cube and
prints η_J, η_M and their change from the finest grid. The default grid (tools/README.md) comes
from this table.
"""

from __future__ import annotations

import argparse

import numpy as np

from hexa_pin.cli import pipe_safe
from hexa_pin.commands._common import int_at_least
from hexa_pin.families.hexa.design import LAYOUTS, MODES
from hexa_pin.indices import IndexSettings, evaluate_gammas

#: Table 2 designs 1, 60 and 120 of the paper (γ with θ_P in degrees).
DESIGNS = {
    1: (0.2152, 0.1500, 119.4262, 0.2486, 0.4492),
    60: (0.1912, 0.1498, 119.9891, 0.2500, 0.4162),
    120: (0.1698, 0.1496, 119.9961, 0.2496, 0.3727),
}


def convergence(grids: list[int], layout: str, mode: str) -> dict[int, np.ndarray]:
    """{n: array (designs, 2) of (η_J, η_M)}."""
    gammas = np.array(list(DESIGNS.values()))
    out = {}
    for n in grids:
        res = evaluate_gammas(gammas, IndexSettings(grid=n, layout=layout, mode=mode))
        out[n] = np.stack([res.eta_J, res.eta_M], axis=-1)
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument(
        "--max-grid", type=int_at_least(3), default=21,
        help="finest grid, points per axis; Δ is taken from it (default 21)",
    )
    p.add_argument("--layout", choices=LAYOUTS, default="radial", help="(default radial)")
    p.add_argument("--mode", choices=MODES, default="minus", help="IK working mode (default minus)")
    args = p.parse_args(argv)
    grids = list(range(3, args.max_grid + 1, 2))
    table = convergence(grids, args.layout, args.mode)
    ref = table[grids[-1]]
    print(
        f"Global indices vs grid ({args.layout}, {args.mode}); Δ = value - value at n={grids[-1]}"
    )
    head = " | ".join(f"#{k} η_J | Δ | η_M | Δ" for k in DESIGNS)
    print(f"| n | {head} |")
    print("|---" * (1 + 4 * len(DESIGNS)) + "|")
    for n in grids:
        cells = []
        for i in range(len(DESIGNS)):
            (j, m), (j0, m0) = table[n][i], ref[i]
            cells += [f"{j:.4f}", f"{j - j0:+.1e}", f"{m:.4f}", f"{m - m0:+.1e}"]
        print(f"| {n} | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    raise SystemExit(pipe_safe(main))
