"""kill -9 at a random moment, then --resume: byte-identical to the uninterrupted run, for
both algorithms with one and two workers (tools/kill_resume.py runs more trials)."""

from __future__ import annotations

import pytest


@pytest.mark.slow
def test_kill_9_at_random_moments_then_resume_is_byte_identical(tool, tmp_path) -> None:
    kill_resume = tool("kill_resume")
    trials = kill_resume.run_trials(["bees", "nsga2"], [1, 2], trials=1, seed=21,
                                    evaluations=3000, grid=3, root=tmp_path)
    assert len(trials) == 4
    assert all(t.identical for t in trials), trials
    for folder in tmp_path.iterdir():  # no temporary file of a killed write survives a resume
        assert not [p.name for p in folder.iterdir() if p.name.endswith(".tmp")], folder
