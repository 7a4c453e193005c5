"""`hexa_pin.families.hexa.model.closures`: the closures file beside a URDF, written and read
back."""

from __future__ import annotations

import pytest

from hexa_pin.errors import ModelFileError
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.model.closures import dump_closures, hexa_closures, parse_closures
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60


def test_closures_round_trip():
    spec = hexa_closures(Design.from_gamma(PAPER_DESIGN_60), urdf="hexa.urdf")
    back = parse_closures(dump_closures(spec))
    assert back == spec
    assert len(back.closures) == 6 and back.actuated_joints[0] == "motor_1"

@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("[unclosed", "not valid YAML"),
        ("- a\n- b\n", "mapping"),
        ("format: other\n", "format"),
        ("format: hexa-pin closures 1\nclosures: []\n", "non-empty list"),
        ("format: hexa-pin closures 1\nclosures: [{name: a, type: 6D, frame_a: x, "
         "frame_b: y}]\nactuated_joints: [m]\n", "type"),
        ("format: hexa-pin closures 1\nclosures: [{name: a, type: 3D, frame_a: x}]\n"
         "actuated_joints: [m]\n", "frame_b"),
        ("format: hexa-pin closures 1\nclosures: [{name: a, type: 3D, frame_a: x, "
         "frame_b: x}]\nactuated_joints: [m]\n", "on itself"),
        ("format: hexa-pin closures 1\nclosures: [{name: a, type: 3D, frame_a: x, "
         "frame_b: y}]\nactuated_joints: [m, m]\n", "unique"),
        ("format: hexa-pin closures 1\nclosures: [{name: a, type: 3D, frame_a: x, "
         "frame_b: y}]\n", "actuated_joints"),
    ],
)
def test_malformed_closures_are_rejected(text, match):
    with pytest.raises(ModelFileError, match=match):
        parse_closures(text)
