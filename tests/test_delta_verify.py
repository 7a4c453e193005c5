"""`hexa-pin verify --family delta`: the battery on the Delta's exact and lumped models."""

from __future__ import annotations

import json

import pytest

from hexa_pin.cli import main


def test_the_exact_delta_passes_every_row(capsys):
    assert main(["verify", "--family", "delta", "--poses", "12", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["passed"]
    assert {r["name"] for r in doc["rows"] if r["passed"]} >= {
        "closure", "jacobian", "jacobian_fd", "mass", "energy", "inverse_dynamics",
        "forward_dynamics", "power_balance"}


def test_the_lumped_delta_fails_on_the_mass_rows_only(capsys):
    # Codourey's lumped rods: the kinematics is the exact model's, the inertia is not
    assert main(["verify", "--family", "delta", "--lumped", "--poses", "12", "--json"]) == 1
    rows = {r["name"]: r for r in json.loads(capsys.readouterr().out)["rows"]}
    assert rows["closure"]["passed"] and rows["jacobian"]["passed"]
    assert not rows["mass"]["passed"] and not rows["inverse_dynamics"]["passed"]


@pytest.mark.parametrize("argv, needle", [
    (["--family", "delta", "--layout", "radial"], "--layout is the Hexa's"),
    (["--lumped"], "--lumped is the Delta's"),
    (["--family", "delta", "--gamma", "0.2,0.05"], "need 5 (r_B, r_P, l_a, l_b, w)"),
])
def test_bad_options_are_one_line_exit_2(argv, needle, capsys):
    assert main(["verify", *argv]) == 2
    err = capsys.readouterr().err
    assert needle in err and len(err.strip().splitlines()) == 1
