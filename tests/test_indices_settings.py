"""`hexa_pin.indices.settings`: what a scoring takes, checked as it is made."""

import json
from dataclasses import asdict

import pytest

from hexa_pin.errors import InvalidDesignError, InvalidInputError
from hexa_pin.families.hexa.constraints import ConstraintLimits
from hexa_pin.indices import IndexSettings

#: A box off-centre in y, as optimiser runs over a box store it.
OFF_CENTRE_BOX = ((-0.04, -0.01, 0.26), (0.03, 0.05, 0.34))


def test_an_unknown_mass_model_is_refused():
    with pytest.raises(InvalidInputError, match="mass_model"):
        IndexSettings(mass_model="lumped")


def test_box_settings_read_back_from_json_are_equal_and_hashable():
    settings = IndexSettings(box=OFF_CENTRE_BOX)
    back = json.loads(json.dumps(asdict(settings)))
    back["limits"] = ConstraintLimits(**back["limits"])
    again = IndexSettings(**back)  # the box arrives as lists
    assert again == settings and hash(again) == hash(settings)


@pytest.mark.parametrize(
    ("box", "fragment"),
    [
        (((0, 0, 0.3), (0, 0, 0.2)), "need finite lower <= upper"),
        (((0, 0), (0, 0)), "need three coordinates"),
        (((0, 0, float("nan")), (0, 0, 0.3)), "need finite lower <= upper"),
        ((0.1, 0.2, 0.3), "need (lower, upper) corners"),
    ],
)
def test_bad_box_is_named(box, fragment):
    with pytest.raises(InvalidInputError) as err:
        IndexSettings(box=box)
    assert fragment in str(err.value)


def test_index_settings_refuse_the_physical_values_a_design_refuses():
    for kwargs, fragment in (
        ({"density": 1e-80}, "density=1e-80"),
        ({"link_radius": 0.0}, "link_radius=0.0"),
        ({"plate_thickness": 1e3}, "plate_thickness=1000.0"),
    ):
        with pytest.raises(InvalidDesignError, match=fragment):
            IndexSettings(**kwargs)
