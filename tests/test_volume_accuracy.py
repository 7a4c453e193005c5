"""The workspace volume's accuracy where the optimiser's designs sit: the boundary located on
the constraint that decides it, the volume against an independent reference, and the error
bound holding that reference.

The references are adaptive cell counts (`hexa_pin.checks.cell_count`, no surface, no
locator) saved with the spread of designs they belong to in tools/workspace_spread.json
(`python tools/workspace_spread.py build`); a few of those designs are measured here."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from hexa_pin.cli import main
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.indices import settings_for
from hexa_pin.volume import design_bounds, workspace_volume
from hexa_pin.volume.field import FieldValues, UsableField
from hexa_pin.volume.lattice import OUTSIDE
from hexa_pin.volume.measure import Plan, measure
from hexa_pin.volume.surface import locate

SPREAD = Path(__file__).resolve().parents[1] / "tools" / "workspace_spread.json"
#: The issue's radial front design: rods 0.6 mm apart across its whole usable set.
ISSUE_GAMMA = (0.29865660460150867, 0.15, 112.35108023392691, 0.17133556433626307,
               0.392013885071495)
#: The default's promise on the volume (the issue's bar).
VOLUME_TOL = 5e-3
#: The locator's distance from the true crossing [fractions of a grid edge] over the issue
#: design's 1 682 boundary edges at 24 steps, mean and 99th percentile: 2.5e-4 and 4.0e-3 with
#: 3 falsi steps on the deciding margin. Weakened: 1.3e-3 and 3.1e-2 with 2 steps, 7.4e-3 and
#: 0.11 with 1, 1.5e-2 / 3.1e-2 and 3.2e-2 / 6.2e-2 for bisection with 4 and 3 steps, 0.38 /
#: 0.78 for falsi on f (the old locator), 0.25 / 0.50 at the edge's midpoint and 0.52 / 0.99
#: at the grid point. These pass only the first, with a factor 2.4 on each side.
LOCATE_MEAN_TOL = 6e-4
LOCATE_P99_TOL = 1e-2
#: The reference's adaptive cell count of a ball of radius 0.1 m (cells to 1/256 of its box):
#: centres in or out, the error averaging out over the boundary cells (measured -0.003 %;
#: +0.13 % and -0.08 % at the two coarser levels).
CELL_COUNT_TOL = 5e-4
#: Samples along each edge to find where f changes sign, then bisection steps to the truth
#: (2^-5 / 2^30 of the edge: far below LOCATE_MEAN_TOL).
EDGE_SAMPLES, TRUTH_STEPS = 33, 30


def _spread(name: str) -> dict[str, Any]:
    designs = json.loads(SPREAD.read_text())["designs"]
    return next(d for d in designs if d["name"] == name)


def _design(entry: dict[str, Any]) -> tuple[Design, Any]:
    from hexa_pin.families.hexa.constraints import ConstraintLimits

    design = Design.from_gamma(entry["gamma"], entry["layout"], entry["mode"])
    return design, settings_for(design, limits=ConstraintLimits(interference=entry["interference"]))


def _boundary_edges(field: UsableField, design: Design, steps: int
                    ) -> tuple[Any, np.ndarray, np.ndarray]:
    """A measurement's fine pass, and its edges (inside point, outside neighbour)."""
    bounds = design_bounds(design, field.settings)
    fine = measure(field, field.names, *bounds, Plan(steps, scan=False, error=False)).fine
    assert fine is not None
    lat = fine.lattice
    sy, sz = lat.shape[1] * lat.shape[2], lat.shape[2]
    offsets = np.array([sy, -sy, sz, -sz, 1, -1])
    inner = np.repeat(fine.inside, 6)
    outer = (fine.inside[:, None] + offsets).ravel()
    keep = fine.state[outer] == OUTSIDE
    return fine, inner[keep], outer[keep]


def _true_crossings(field: Any, p_in: np.ndarray, p_out: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray]:
    """Where f changes sign on each edge, and which edges change sign exactly once."""
    ts = np.linspace(0.0, 1.0, EDGE_SAMPLES)
    points = p_in[:, None] + ts[None, :, None] * (p_out - p_in)[:, None]
    inside = (field(points.reshape(-1, 3)).f >= 0.0).reshape(len(p_in), EDGE_SAMPLES)
    change = inside[:, 1:] != inside[:, :-1]
    k = np.argmax(change, axis=1)
    a, b = ts[k], ts[k + 1]
    for _ in range(TRUTH_STEPS):
        mid = (a + b) / 2.0
        ok = field(p_in + mid[:, None] * (p_out - p_in)).f >= 0.0
        a, b = np.where(ok, mid, a), np.where(ok, b, mid)
    return (a + b) / 2.0, change.sum(axis=1) == 1


def test_the_boundary_is_located_on_the_constraint_that_decides_it():
    """Every boundary edge of the issue's design (the rods' tiny margin inside, inv_kM, reach
    and the universal joint deciding outside): the located crossing against bisection to
    2^-35 of the edge. Fails with bisection, fewer falsi steps, falsi on f, or the vertex
    left on the grid (the numbers at LOCATE_MEAN_TOL)."""
    design = Design.from_gamma(ISSUE_GAMMA, "radial", "minus")
    field = UsableField(Geometry.of(design), settings_for(design))
    fine, inner, outer = _boundary_edges(field, design, 24)
    lat = fine.lattice
    p_in, p_out = lat.positions(inner), lat.positions(outer)
    truth, single = _true_crossings(field, p_in, p_out)
    located = locate(field, p_in, p_out, field(p_in).all_margins(), fine.margins_at(outer),
                     fine.code[outer])
    error = np.abs(located.t - truth)[single]
    assert single.mean() > 0.9 and len(error) > 1000
    assert error.mean() < LOCATE_MEAN_TOL, error.mean()
    assert np.quantile(error, 0.99) < LOCATE_P99_TOL, np.quantile(error, 0.99)
    # the bracket holds the crossing it reports
    assert np.all((located.t_a <= truth + 1e-9) & (truth <= located.t_b + 1e-9))


def test_a_field_without_margins_is_located_on_f():
    """A solid given by f alone (one margin): a ball, whose f is the distance to its sphere,
    linear along any line through its centre, so the first falsi step is exact."""
    def ball(p: np.ndarray) -> FieldValues:
        return FieldValues(0.1 - np.linalg.norm(p, axis=1), np.zeros(len(p), np.int8))

    p_in = np.array([[0.05, 0.0, 0.0], [0.0, 0.0, 0.09]])
    p_out = np.array([[0.15, 0.0, 0.0], [0.0, 0.0, 0.12]])
    located = locate(ball, p_in, p_out, ball(p_in).all_margins(), ball(p_out).all_margins(),
                     np.zeros(2, np.int8), 1)
    assert located.t == pytest.approx([0.5, 1.0 / 3.0], abs=1e-12)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["issue-radial-front", "table2-60-tangential-minus",
                                  "front-tangential-37", "random-radial-minus-0"])
def test_default_volume_within_half_a_percent_and_its_bound_holds(name):
    entry = _spread(name)
    design, settings = _design(entry)
    r = workspace_volume(design, settings, scan=False, inscribed=())
    for key in ("usable", "reachable"):
        reference = entry["reference"][key]["volume"]
        value = getattr(r, f"{key}_volume")
        bound = getattr(r, f"{key}_volume_error")
        assert abs(value / reference - 1.0) < VOLUME_TOL, (key, value, reference)
        assert abs(value - reference) <= bound, (key, value, reference, bound)


def test_the_bound_holds_at_the_optimisers_setting():
    from hexa_pin.volume.volumes import COARSE_REFINE_STEPS, COARSE_STEPS

    entry = _spread("issue-radial-front")
    design, settings = _design(entry)
    r = workspace_volume(design, settings, steps=COARSE_STEPS, refine_steps=COARSE_REFINE_STEPS,
                         scan=False, reachable=False, inscribed=())
    reference = entry["reference"]["usable"]["volume"]
    assert abs(r.usable_volume - reference) <= r.usable_volume_error
    assert r.usable_volume_error < 0.5 * reference  # a bound, not a shrug


def test_workspace_command_reports_the_bound(capsys):
    """The acceptance command at the default: within 0.5 % of the issue's 0.01846 m³ and its
    bound holding it; the table shows the bound too."""
    gamma = ",".join(str(g) for g in ISSUE_GAMMA)
    assert main(["workspace", "--gamma", gamma, "--layout", "radial", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    reference = _spread("issue-radial-front")["reference"]["usable"]["volume"]
    assert abs(out["usable_volume"] / reference - 1.0) < VOLUME_TOL
    assert abs(out["usable_volume"] - reference) <= out["usable_volume_error"]
    assert out["reachable_volume_error"] > 0.0
    assert main(["workspace", "--gamma", gamma, "--layout", "radial", "--steps", "16"]) == 0
    table = capsys.readouterr().out
    assert "usable" in table and "+-" in table


@pytest.mark.slow
def test_largest_box_and_cylinder_of_the_issue_design_are_usable_and_tight():
    """On the design whose volume read 6 % low: the shapes inside the usable set (every
    sampled point usable, on the numpy reference), and grown by a grid step they are not."""
    from hexa_pin.checks.volume import box_samples, cylinder_samples

    design = Design.from_gamma(ISSUE_GAMMA, "radial", "minus")
    s = settings_for(design)
    r = workspace_volume(design, s, reachable=False, scan=False)
    h = r.resolution
    usable, total = box_samples(design, s, r.box_center, r.box_size, 9)
    assert usable == total
    grown, more = box_samples(design, s, r.box_center, r.box_size + h, 17)
    assert grown < more
    usable, total = cylinder_samples(design, s, r.cylinder_center, r.cylinder_radius,
                                     r.cylinder_height, 9)
    assert usable == total
    grown, more = cylinder_samples(design, s, r.cylinder_center, r.cylinder_radius + h / 2,
                                   r.cylinder_height + h, 17)
    assert grown < more


def test_the_reference_cell_count_of_a_ball_and_of_two():
    """The reference itself against a closed form: a ball on the column, and a second ball
    off it that is not counted (not face-connected to the column), and the counts converge."""
    from hexa_pin.checks.cell_count import reference_volume

    centres, radius = np.array([[0.0, 0.0, 0.3], [0.45, 0.0, 0.3]]), 0.1

    def inside(p: np.ndarray) -> np.ndarray:
        return np.linalg.norm(p[:, None] - centres[None], axis=-1).min(axis=1) <= radius

    count = reference_volume(inside, np.array([-0.8, -0.8, 0.0]), np.array([0.8, 0.8, 0.7]))
    exact = 4.0 / 3.0 * np.pi * radius**3
    assert abs(count.volume / exact - 1.0) < CELL_COUNT_TOL
    assert not count.touches_box and len(count.volumes) == 3
    assert abs(count.volumes[-1] / exact - 1) < abs(count.volumes[0] / exact - 1)


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (["check", "--file", "no-such-spread.json"], "no such file"),
        (["rank", "--fronts", "no-such-run"], "not a finished optimize run"),
        (["build", "--out", str(SPREAD)], "give --force to replace it"),
    ],
)
def test_spread_tool_refuses_bad_input_in_one_line(tool, capsys, argv, fragment):
    with pytest.raises(SystemExit) as exit_:
        tool("workspace_spread").main(argv)
    assert exit_.value.code == 2
    assert fragment in capsys.readouterr().err.strip().splitlines()[-1]
