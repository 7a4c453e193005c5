import dataclasses
import math

import numpy as np
import pytest
from tolerances import FOUR_DECIMALS_TOL

from hexa_pin import PAPER_DESIGN_60, Design
from hexa_pin.errors import InvalidDesignError, InvalidInputError
from hexa_pin.families.hexa.design import parse_gamma
from hexa_pin.families.hexa.paper import PAPER_LOWER, PAPER_UPPER

#: Eq. 2 makes the chords equal through θ_B = 2 asin(r_P sin(θ_P/2) / r_B); norms of point
#: differences on the two rings then agree to a few ulps of ~0.26 m (to the bit, as seen).
CHORD_TOL = 1e-14


def test_hexa_condition_equal_chords():
    d = Design.from_gamma(PAPER_DESIGN_60)
    b, p = d.base_points, d.platform_points
    chord = np.linalg.norm(p[0] - p[1])
    assert np.linalg.norm(b[0] - b[1]) == pytest.approx(chord, rel=CHORD_TOL)
    assert math.degrees(d.theta_B) == pytest.approx(85.4484, abs=FOUR_DECIMALS_TOL)


def test_angles_and_frames():
    d = Design.from_gamma(PAPER_DESIGN_60, layout="tangential")
    deg = np.degrees(d.platform_angles)
    t = 119.9891
    assert deg == pytest.approx(
        [-t / 2, t / 2, 120 - t / 2, 120 + t / 2, -120 - t / 2, -120 + t / 2]
    )
    # x is the bisector of the first hinge pair
    assert d.base_points[0, 1] == pytest.approx(-d.base_points[1, 1])
    # tangential arms of a pair point apart
    e = d.arm_directions
    assert np.dot(e[1] - e[0], d.base_points[1] - d.base_points[0]) > 0
    assert np.allclose(np.linalg.norm(e, axis=1), 1) and np.allclose(e[:, 2], 0)
    # h = e x z lifts the arm toward +z for positive theta
    assert np.allclose(np.cross(d.hinge_axes, e), [0, 0, 1])


def test_gamma_round_trip_and_frozen():
    d = Design.from_gamma(PAPER_DESIGN_60)
    assert d.gamma == pytest.approx(PAPER_DESIGN_60)
    with pytest.raises(dataclasses.FrozenInstanceError):
        d.r_B = 1.0  # type: ignore[misc]
    assert d.replace(l1=0.2).l1 == 0.2


@pytest.mark.parametrize(
    ("gamma", "kwargs", "fragment"),
    [
        ((0.2, 0.1, 60, 0.2, -0.3), {}, "l2=-0.3"),
        ((0.2, 0.0, 60, 0.2, 0.3), {}, "r_P=0.0"),
        ((0.2, 0.1, 0.0, 0.2, 0.3), {}, "outside (0, 120]"),
        ((0.2, 0.1, 121, 0.2, 0.3), {}, "outside (0, 120]"),
        ((0.2, 0.1, float("nan"), 0.2, 0.3), {}, "finite"),
        ((0.10, 0.15, 120, 0.2, 0.3), {}, "no theta_B"),
        ((0.2, 0.1, 60, 0.2, 0.3), {"layout": "spiral"}, "layout='spiral'"),
        ((0.2, 0.1, 60, 0.2, 0.3), {"mode": "up"}, "mode='up'"),
        ((0.2, 0.1, 60, 0.2, 0.3), {"density": 0.0}, "density"),
        # so small that the indices' products of lengths and masses underflow
        ((0.2, 0.1, 60, 0.2, 0.3), {"density": 1e-80}, "density=1e-80 kg/m^3 is outside [0.001,"),
        ((2e-37, 1e-37, 60, 2e-37, 3e-37), {}, "r_B=2e-37 m is outside [0.0001, 100]"),
        ((0.2, 0.1, 60, 0.2), {}, "needs 5 values"),
    ],
)
def test_bad_designs_are_refused_with_the_value(gamma, kwargs, fragment):
    with pytest.raises(InvalidDesignError) as info:
        Design.from_gamma(gamma, **kwargs)
    assert fragment in str(info.value)


@pytest.mark.parametrize("text", ["1,2", "a,b,c,d,e", "0.2,0.1,60,0.2"])
def test_parse_gamma_rejects(text):
    with pytest.raises(InvalidInputError):
        parse_gamma(text)


def test_paper_bounds_all_have_theta_B():
    # r_P sin(theta_P/2) <= 0.15 <= r_B everywhere in eq. 65's box
    corners = np.array(np.meshgrid(*zip(PAPER_LOWER, PAPER_UPPER, strict=True))).reshape(5, -1).T
    for g in corners:
        Design.from_gamma(g)
