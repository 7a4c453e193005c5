"""The scripts of tools/ refuse bad flags as the CLI does, and their checks set the exit status."""

from __future__ import annotations

import pytest


@pytest.mark.parametrize(
    ("name", "argv", "fragment"),
    [
        ("bench_indices", ["--repeats", "0"], "--repeats: 0 must be >= 1"),
        ("bench_indices", ["--designs", "-1"], "--designs: -1 must be >= 1"),
        ("bench_indices", ["--seed", "-2"], "--seed: -2 must be >= 0"),
        ("grid_convergence", ["--max-grid", "1"], "--max-grid: 1 must be >= 3"),
        ("grid_convergence", ["--layout", "diagonal"], "invalid choice: 'diagonal'"),
        ("compare_optimisers", ["--seeds", "0"], "--seeds: 0 must be >= 1"),
        ("compare_optimisers", ["--jobs", "two"], "'two' is not an integer"),
        ("mjcf_agreement", ["--designs", "-1"], "--designs: -1 must be >= 0"),
        ("capsule_distances", ["--pairs", "0"], "--pairs: 0 must be >= 1"),
        ("loader_torques", ["--tilt", "nan"], "--tilt: nan deg is outside [0, 45]"),
        ("loader_torques", ["--poses", "0"], "--poses: 0 must be >= 1"),
    ],
)
def test_bad_flag_is_one_line_and_exit_2(tool, capsys, name, argv, fragment):
    with pytest.raises(SystemExit) as exit_:
        tool(name).main(argv)
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert fragment in err.strip().splitlines()[-1] and "error:" in err, err


def test_mjcf_agreement_exit_status_follows_the_check(tool, capsys, monkeypatch):
    mjcf_agreement = tool("mjcf_agreement")
    assert mjcf_agreement.main(["--designs", "0", "--poses", "2"]) == 0
    assert capsys.readouterr().out.rstrip().endswith("-> agree")
    # A check that fails must give 1, or the 0 above says nothing.
    monkeypatch.setattr(mjcf_agreement.MjcfAgreement, "ok", property(lambda self: False))
    assert mjcf_agreement.main(["--designs", "0", "--poses", "2"]) == 1
    assert capsys.readouterr().out.rstrip().endswith("-> DISAGREE")
