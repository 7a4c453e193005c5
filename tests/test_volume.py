"""The workspace volume: its engine on solids of known volume, its fields against the numpy
reference and the IK, the design's volume against Monte Carlo, the inscribed shapes against
samples of them, components, and bad input. Coarse grids: a few seconds in all."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate

from hexa_pin.checks.volume import (
    box_samples,
    cylinder_samples,
    measure_one_leg,
    monte_carlo_volume,
    one_leg_volume,
    wilson_interval,
)
from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.constraints import ConstraintLimits
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.geometry import Geometry
from hexa_pin.families.hexa.kinematics import leg_state
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60
from hexa_pin.families.hexa.workspace import tilt_set
from hexa_pin.indices import settings_for
from hexa_pin.volume import design_bounds, workspace_volume
from hexa_pin.volume.field import FieldValues, ReachField, UsableField, reach_margins
from hexa_pin.volume.measure import Plan, measure

#: Steps across the set in these tests: coarse, so each measurement takes well under a second.
STEPS = 24
#: A ball of radius 0.1 m measured at STEPS steps across: -0.12 % (-0.45 % without the chord
#: correction), 0.7 % allowed. The error falls faster than the step: halving the steps
#: multiplies it by about 5 (measured 4.9; 4.1 without the correction); at least
#: BALL_ORDER_RATIO, where a first-order error (cells counted whole, say) would give 2.
BALL_TOL = 7e-3
BALL_ORDER_RATIO = 3.0
#: One leg's reachable set at 32 steps against its closed form: -0.03 % measured (-0.23 %
#: without the chord correction; the solid's cusps on the motor axis converge more slowly
#: than a smooth surface), 0.5 % allowed.
ONE_LEG_TOL = 5e-3
#: The closed form against scipy's quad of the same integral: both to ~1e-12.
QUAD_TOL = 1e-9
#: The reach screen against LegState.reach_margin: the same formula, to rounding.
REACH_TOL = 1e-12
#: The kernel's scaled margins against the numpy reference's (1e-10 in the kernel's tests).
FIELD_TOL = 1e-9
#: Scoring each mirror pair once against scoring every point: rounding only.
MIRROR_TOL = 1e-9


def _paper_pairs(layout: str = "tangential", mode: str = "minus") -> tuple[Design, object]:
    design = Design.from_gamma(PAPER_DESIGN_60, layout, mode)
    return design, settings_for(design, limits=ConstraintLimits(interference="paper"))


class Balls:
    """A field that is inside two balls: one on the column, one off it."""

    names = ("ball",)

    def __init__(self, centres: list[tuple[float, float, float]], radius: float) -> None:
        self.centres, self.radius = np.array(centres), radius

    def __call__(self, positions: np.ndarray) -> FieldValues:
        d = np.linalg.norm(positions[:, None] - self.centres[None], axis=-1).min(axis=1)
        return FieldValues(self.radius - d, np.zeros(len(d), np.int8))


def test_a_ball_on_the_column_and_one_off_it():
    radius = 0.1
    field = Balls([(0.0, 0.0, 0.3), (0.5, 0.0, 0.3)], radius)
    lower, upper = np.array([-0.8, -0.8, -0.01]), np.array([0.8, 0.8, 0.7])
    m = measure(field, field.names, lower, upper, Plan(STEPS))
    exact = 4.0 / 3.0 * math.pi * radius**3
    assert len(m.central_volumes) == 1
    assert abs(m.volume / exact - 1.0) < BALL_TOL
    assert abs(m.volume - exact) <= m.error  # the estimator's own bound holds the answer
    coarse = measure(field, field.names, lower, upper, Plan(STEPS // 2, scan=False))
    assert abs(coarse.volume / exact - 1) > BALL_ORDER_RATIO * abs(m.volume / exact - 1)
    # the scan finds the other ball, at its own coarse step (0.067 m: a rough volume)
    assert len(m.other_volumes) == 1 and 0.5 < m.other_volumes[0] / exact < 1.2
    # and the surface is closed: every edge is shared by exactly two triangles
    faces = m.surface.faces
    edges = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), 1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    assert np.all(counts == 2)


def test_one_leg_closed_form_against_quadrature():
    d = Design.from_gamma(PAPER_DESIGN_60)
    l1, l2 = d.l1, d.l2

    def width(u: float) -> float:  # the section's extent in w at distance u from the axis
        outer = math.sqrt(max(l2**2 - (u - l1) ** 2, 0.0))
        inner = math.sqrt(max(l2**2 - (u + l1) ** 2, 0.0))
        return 2.0 * (outer - inner)

    quad = math.pi * integrate.quad(lambda u: u * width(u), 0.0, l1 + l2, points=[l2 - l1],
                                    limit=200, epsabs=1e-14)[0]
    assert abs(one_leg_volume(l1, l2) / quad - 1.0) < QUAD_TOL


def test_one_leg_reachable_set_against_its_closed_form():
    d = Design.from_gamma(PAPER_DESIGN_60)
    m = measure_one_leg(d, settings_for(d), 32)
    exact = one_leg_volume(d.l1, d.l2)
    assert abs(m.volume / exact - 1.0) < ONE_LEG_TOL
    assert abs(m.volume - exact) <= m.error


@pytest.mark.parametrize("layout", ["radial", "tangential"])
def test_reach_screen_is_the_ik_reach_margin(layout):
    d = Design.from_gamma(PAPER_DESIGN_60, layout)
    geom = Geometry.of(d)
    rng = np.random.default_rng(3)
    pos = rng.uniform([-0.5, -0.5, -0.1], [0.5, 0.5, 0.7], (400, 3))
    rots = tilt_set(10.0, 3)
    ours = reach_margins(geom, pos, rots)
    state = leg_state(geom, np.repeat(pos, len(rots), 0), np.tile(rots, (len(pos), 1, 1)))
    theirs = state.reach_margin.min(axis=-1).reshape(len(pos), len(rots))
    finite = np.isfinite(theirs)
    assert np.array_equal(finite, np.isfinite(ours))
    assert np.max(np.abs(ours[finite] - theirs[finite])) < REACH_TOL


def test_kernel_field_is_the_reference_field():
    d, s = _paper_pairs()
    geom = Geometry.of(d)
    pos = np.random.default_rng(4).uniform([-0.4, -0.4, 0.0], [0.4, 0.4, 0.6], (600, 3))
    fast, ref = UsableField(geom, s).margins(pos), UsableField(geom, s, "numpy").margins(pos)
    finite = np.isfinite(ref)
    assert np.array_equal(finite, np.isfinite(fast))
    assert np.max(np.abs(fast[finite] - ref[finite])) < FIELD_TOL


def test_volume_within_the_monte_carlo_interval_of_the_reference():
    d, s = _paper_pairs()
    r = workspace_volume(d, s, steps=STEPS)
    assert r.components == 1 and not r.other_volumes
    # sample the usable set's box widened by two steps: the reference must find nothing
    # usable beyond it (checked on the whole design box, more coarsely)
    v = r.surface.vertices
    lower, upper = v.min(axis=0) - 2 * r.resolution, v.max(axis=0) + 2 * r.resolution
    mc = monte_carlo_volume(d, s, lower, upper, 6000, np.random.default_rng(5))
    assert mc.contains(r.usable_volume), (mc, r.usable_volume)
    whole = monte_carlo_volume(d, s, *design_bounds(d, s), 3000, np.random.default_rng(6))
    assert whole.contains(r.usable_volume), (whole, r.usable_volume)


def test_pieces_off_the_column_add_up_to_the_monte_carlo_volume():
    """Design 60 tangential/plus: its usable set is a central piece and pieces joined to it
    through necks about 1 cm wide. All of them together, the central one at 48 steps and the
    others from the scan, against Monte Carlo over the whole design box (the scan at 24
    steps across the box gave 0.0167 m³, outside the interval [0.0191, 0.0231])."""
    d, s = _paper_pairs("tangential", "plus")
    r = workspace_volume(d, s, steps=48, reachable=False, inscribed=())
    total = r.usable_volume + sum(r.other_volumes)
    mc = monte_carlo_volume(d, s, *design_bounds(d, s), 20_000, np.random.default_rng(1))
    assert r.other_volumes and mc.contains(total), (mc, total)


def test_wilson_interval_holds_the_share_and_narrows():
    lo, hi = wilson_interval(30, 100)
    assert lo < 0.3 < hi
    lo2, hi2 = wilson_interval(300, 1000)
    assert hi2 - lo2 < hi - lo
    assert wilson_interval(0, 50)[0] == pytest.approx(0.0, abs=1e-15)


@pytest.mark.slow
@pytest.mark.parametrize("mode", ["minus", "plus"])
def test_inscribed_box_and_cylinder_are_usable_and_grown_they_are_not(mode):
    d, s = _paper_pairs("tangential", mode)
    r = workspace_volume(d, s, steps=STEPS, reachable=False, scan=False)
    h = r.resolution
    usable, total = box_samples(d, s, r.box_center, r.box_size, 9)
    assert usable == total
    # grown by a step, a face crosses the boundary somewhere: a finer lattice finds where
    grown, more = box_samples(d, s, r.box_center, r.box_size + h, 17)
    assert grown < more
    usable, total = cylinder_samples(d, s, r.cylinder_center, r.cylinder_radius,
                                     r.cylinder_height, 9)
    assert usable == total
    grown, more = cylinder_samples(d, s, r.cylinder_center, r.cylinder_radius + h / 2,
                                   r.cylinder_height + h, 17)
    assert grown < more
    assert r.cylinder_height == pytest.approx(2 * r.cylinder_radius)  # aspect 1


def test_box_follows_its_aspect_ratio():
    d, s = _paper_pairs()
    r = workspace_volume(d, s, steps=16, aspect=(2, 2, 1), reachable=False, scan=False)
    assert r.box_size[0] == pytest.approx(r.box_side) and r.box_size[2] == pytest.approx(
        r.box_side / 2)


def test_mirror_pairs_scored_once_give_the_same_volume():
    d, s = _paper_pairs()
    geom = Geometry.of(d)
    field = UsableField(geom, s)
    lower, upper = design_bounds(d, s)
    a = measure(field, field.names, lower, upper, Plan(16, scan=False, mirror=True))
    b = measure(field, field.names, lower, upper, Plan(16, scan=False, mirror=False))
    assert abs(a.volume / b.volume - 1.0) < MIRROR_TOL
    assert a.evaluations < 0.6 * b.evaluations


def test_no_usable_position_is_volume_zero_with_a_reason():
    d = Design.from_gamma(PAPER_DESIGN_60)  # every rod pair checked: legs 2 and 3 touch
    r = workspace_volume(d, steps=16)
    assert r.usable_volume == 0.0 and r.components == 0
    assert "rod_clearance" in r.reason and r.reachable_volume > 0.1
    assert r.box_side == 0.0 and r.cylinder_radius == 0.0
    assert r.summary()["usable_volume"] == 0.0


def test_tilts_only_take_room_away():
    d, s = _paper_pairs()
    plain = workspace_volume(d, s, steps=16, reachable=False, scan=False)
    tilted = workspace_volume(d, s.__class__(**{**s.__dict__, "max_tilt_deg": 5.0,
                                                "tilt_steps": 3}),
                              steps=16, reachable=False, scan=False)
    assert 0.0 < tilted.usable_volume < plain.usable_volume


def test_summary_has_the_issue_keys_and_shares_add_up():
    d, s = _paper_pairs()
    r = workspace_volume(d, s, steps=16)
    keys = {"usable_volume", "reachable_volume", "components", "box_side", "box_center",
            "cylinder_radius", "cylinder_height", "resolution"}
    assert keys <= set(r.summary())
    assert sum(b.share for b in r.bounded_by.values()) == pytest.approx(1.0)
    assert r.usable_volume < r.reachable_volume


@pytest.mark.parametrize(
    ("kwargs", "fragment"),
    [
        ({"aspect": (1, 0, 1)}, "side ratios > 0"),
        ({"aspect": (1, 1)}, "side ratios > 0"),
        ({"cylinder_aspect": -1.0}, "height/diameter"),
        ({"resolution": 0.0}, r"resolution 0 m is outside \(0, "),
        ({"resolution": 2e-4}, "over hexa-pin's memory budget"),
        ({"steps": 1}, "steps=1"),
    ],
)
def test_bad_input_is_one_error(kwargs, fragment):
    d, s = _paper_pairs()
    with pytest.raises(InvalidInputError, match=fragment):
        workspace_volume(d, s, **kwargs)


def test_reach_field_names_what_bounds_the_reachable_set():
    d, s = _paper_pairs()
    field = ReachField(Geometry.of(d), s)
    # the reachable set is symmetric about the base plane: (0, 0, -0.3) reaches as (0, 0, 0.3)
    below = field(np.array([[0.0, 0.0, -0.3], [0.0, 0.0, 0.3], [0.0, 0.0, 2.0]]))
    assert list(below.f >= 0) == [False, True, False]
    assert [field.names[c] for c in below.code] == ["base_plane", "reach", "reach"]
