"""One memory budget for everything a user's number or file sizes: grids, paths, input files.

Every grid, path, tilt set and input file is checked against `MEMORY_BUDGET_BYTES` from its
size alone, before anything is allocated or read, and a request over it is one
`InvalidInputError` naming the request, what it would take, the budget and what to change.
The caps elsewhere (`hexa_pin.families.hexa.workspace.MAX_POSES`, `hexa_pin.cycle.timing.MAX_GRID`,
the input
files' sizes in `hexa_pin.io.inputs`) are this budget divided by what one item costs.
"""

from __future__ import annotations

import math

from hexa_pin.errors import InvalidInputError

#: What one command may hold in memory [bytes]: 4 GiB. The largest request anyone needs
#: (a workspace measured at 4x the default steps, a cycle on MAX_GRID intervals, a run of a
#: million evaluations) fits in a quarter of it, and a laptop of 8 GiB, or a shared
#: machine running a few commands at once, still has room: past it, a mistyped number
#: (`--steps 5000`, a task of a million waypoints) is refused in one line instead of
#: taking the machine down with it.
MEMORY_BUDGET_BYTES = 4 * 2**30


def size_text(nbytes: float) -> str:
    """A byte count for people: '4 GiB', '120 MiB', '1.2e+03 GiB' (never an overflow)."""
    if not math.isfinite(nbytes):
        return "unbounded memory"
    for unit, scale in (("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if nbytes >= scale:
            return f"{nbytes / scale:.3g} {unit}"
    return f"{nbytes:.0f} bytes"


def check_memory(nbytes: float, what: str, fix: str) -> None:
    """Refuse a request that would take more than the budget.

    Args:
        nbytes: what the request would hold at once [bytes] (a float: may be inf or huge).
        what: the request, as the user gave it ("--steps 600: a scan of 2.2e+08 points").
        fix: what to change ("use --steps <= 270").

    Raises:
        InvalidInputError: nbytes over MEMORY_BUDGET_BYTES (or not a number), in one line.
    """
    if not nbytes <= MEMORY_BUDGET_BYTES:  # NaN and inf are over too
        raise InvalidInputError(
            f"{what} needs about {size_text(nbytes)}, over hexa-pin's memory budget of "
            f"{size_text(MEMORY_BUDGET_BYTES)} (hexa_pin.io.budget.MEMORY_BUDGET_BYTES); {fix}")


def most_items(bytes_per_item: float, share: float = 1.0) -> int:
    """How many items of `bytes_per_item` fit in `share` of the budget (at least 1)."""
    return max(1, int(MEMORY_BUDGET_BYTES * share // bytes_per_item))


def product(counts: tuple[float, ...] | list[float]) -> float:
    """The product of counts as a float that saturates at inf (no OverflowError, no numpy
    warning): the size of a grid from its sides, however large they are."""
    total = 1.0
    for c in counts:
        if not c < math.inf:
            return math.inf
        total *= float(c)
        if total > 1e300:
            return math.inf
    return total
