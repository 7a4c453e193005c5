"""Capsule distances of near-parallel links: coal and hexa-pin's segment distance, exactly.

    python tools/capsule_distances.py [--pairs 6000] [--seed 0]

`verify` checks the link clearances against coal's capsule distances on the Pinocchio
model, and the size of its tolerance (`hexa_pin.checks.verify.CLEARANCES_TOL`) comes from here:
pairs of capsules of the Hexa's sizes whose axes are 1e-12 to 1e-1 rad from parallel,
measured against the exact distance (rational arithmetic on the same float inputs, so the
only rounding left is the final square root). Prints the worst error of each by angle, and
coal's worst among the pairs it does not take as parallel: its capsule-capsule distance
(`src/distance/capsule_capsule.cpp`, after Ericson's closest points of two segments) takes
them as parallel when |d1|²|d2|² - (d1·d2)² = (L1 L2 sin θ)² is at most 100 ε, an absolute
threshold in m⁴, and then fixes one end of a segment instead of solving for it.
"""

from __future__ import annotations

import argparse
import math
from fractions import Fraction

import coal
import numpy as np

from hexa_pin.cli import pipe_safe
from hexa_pin.commands._common import positive_int, seed_int
from hexa_pin.families.hexa.constraints import segment_distance

RADIUS = 0.01  # [m] the paper's link radius
LENGTHS = (0.05, 0.8)  # [m] link lengths, about the paper's ranges of l1 and l2
DECADES = range(-12, -1)  # log10 of the angle between the axes [rad]
#: coal's threshold on a e - b², as in its capsule-capsule distance (100 machine epsilons)
COAL_PARALLEL = 100 * np.finfo(float).eps


def coal_takes_as_parallel(d1: np.ndarray, d2: np.ndarray) -> bool:
    """Whether coal's capsule-capsule distance treats these segment directions as parallel."""
    a, b, e = float(d1 @ d1), float(d1 @ d2), float(d2 @ d2)
    return max(a * e - b * b, 0.0) <= COAL_PARALLEL


def _exact_sq(a1, b1, a2, b2) -> Fraction:
    """Squared distance between segments, in rational arithmetic."""
    A1, B1, A2, B2 = ([Fraction(float(c)) for c in p] for p in (a1, b1, a2, b2))

    def sub(u, v):
        return [x - y for x, y in zip(u, v, strict=True)]

    def dot(u, v):
        return sum((x * y for x, y in zip(u, v, strict=True)), Fraction(0))

    def point_segment(p, a, b):
        d = sub(b, a)
        s = min(max(dot(sub(p, a), d) / dot(d, d), Fraction(0)), Fraction(1))
        r = sub(p, [x + s * y for x, y in zip(a, d, strict=True)])
        return dot(r, r)

    best = min(point_segment(A1, A2, B2), point_segment(B1, A2, B2),
               point_segment(A2, A1, B1), point_segment(B2, A1, B1))
    d1, d2, w = sub(B1, A1), sub(B2, A2), sub(A1, A2)
    a, b, c, d, e = dot(d1, d1), dot(d1, d2), dot(d2, d2), dot(d1, w), dot(d2, w)
    den = a * c - b * b
    if den > 0:
        s, t = (b * e - c * d) / den, (a * e - b * d) / den
        if 0 <= s <= 1 and 0 <= t <= 1:
            r = [w_ + s * x - t * y for w_, x, y in zip(w, d1, d2, strict=True)]
            best = min(best, dot(r, r))
    return best


def _placement(a: np.ndarray, b: np.ndarray) -> coal.Transform3s:
    """Coal's capsule axis is its local z, centred: rotate z onto b - a, centre at the middle."""
    n = (b - a) / np.linalg.norm(b - a)
    n = n if n[2] >= 0.0 else -n  # a capsule is the same either way up; keeps 1 + n_z >= 1
    v = np.cross([0.0, 0.0, 1.0], n)
    K = np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])
    R = np.eye(3) + K + K @ K / (1.0 + n[2])
    return coal.Transform3s(R, (a + b) / 2)


def measure(pairs: int, seed: int) -> dict[int, list[float]]:
    """Per decade of the angle between the axes: [pairs, worst coal error, worst hexa-pin
    error, worst coal error where coal does not take the pair as parallel (NaN if it takes
    every pair of the decade as parallel)], errors against the exact distance [m]."""
    rng = np.random.default_rng(seed)
    worst = {k: [0, 0.0, 0.0, math.nan] for k in DECADES}
    request = coal.DistanceRequest()
    for _ in range(pairs):
        length = rng.uniform(*LENGTHS)
        angle = 10.0 ** rng.uniform(DECADES.start, DECADES.stop)
        d1 = rng.normal(size=3)
        d1 *= length / np.linalg.norm(d1)
        side = np.cross(d1, rng.normal(size=3))
        d2 = math.cos(angle) * d1 + math.sin(angle) * length * side / np.linalg.norm(side)
        a1 = rng.normal(size=3) * 0.1
        a2 = a1 + rng.normal(size=3) * 0.03 + d1 * rng.uniform(-1.2, 1.2)
        b1, b2 = a1 + d1, a2 + d2
        capsules = [coal.Capsule(RADIUS, float(np.linalg.norm(d))) for d in (d1, d2)]
        result = coal.DistanceResult()
        coal.distance(capsules[0], _placement(a1, b1), capsules[1], _placement(a2, b2),
                      request, result)
        exact = math.sqrt(_exact_sq(a1, b1, a2, b2)) - 2.0 * RADIUS
        ours = float(segment_distance(a1, b1, a2, b2)) - 2.0 * RADIUS
        row = worst[min(max(math.floor(math.log10(angle)), DECADES.start), DECADES.stop - 1)]
        row[0] += 1
        row[1] = max(row[1], abs(result.min_distance - exact))
        row[2] = max(row[2], abs(ours - exact))
        if not coal_takes_as_parallel(d1, d2):
            row[3] = np.fmax(row[3], abs(result.min_distance - exact))
    return worst


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument(
        "--pairs", type=positive_int, default=6000,
        help="random pairs, angles spread over the decades (default 6000)",
    )
    p.add_argument("--seed", type=seed_int, default=0, help="of the random pairs (default 0)")
    args = p.parse_args(argv)
    worst = measure(args.pairs, args.seed)
    print(f"{args.pairs} capsule pairs, radius {RADIUS} m, lengths {LENGTHS[0]}-{LENGTHS[1]} m; "
          "worst |distance - exact| [m]")
    print("| angle between axes [rad] | pairs | coal | coal, not taken as parallel | hexa-pin |")
    print("|---|---|---|---|---|")
    for k, (n, e_coal, e_ours, e_solved) in worst.items():
        solved = "none" if math.isnan(e_solved) else f"{e_solved:.1e}"
        print(f"| 1e{k}–1e{k + 1} | {n} | {e_coal:.1e} | {solved} | {e_ours:.1e} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(pipe_safe(main))
