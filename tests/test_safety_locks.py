"""One owner per output folder or file: a second process is refused in one line naming the
holder's pid; a lock left by a killed holder blocks nobody."""

from __future__ import annotations

import json
import signal
from pathlib import Path

import pytest
from safety_util import TINY, cli, held_lock, leftovers, one_line_error, tiny_run, wait_for

from hexa_pin.cli import main
from hexa_pin.io.locks import FOLDER_LOCK, file_lock_path


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tiny_run(tmp_path_factory.mktemp("locks") / "run")


def test_a_second_optimize_into_a_running_folder_is_refused(tmp_path: Path, capsys) -> None:
    out = tmp_path / "run"
    # long enough to be running throughout: it is killed below
    proc = cli(["optimize", "--out", str(out), "--evaluations", "5000000", *TINY])
    try:
        wait_for(lambda: (out / "history.csv").exists(), proc, what="the first iteration")
        for argv in (["optimize", "--out", str(out), "--force", "--evaluations", "150", *TINY],
                     ["optimize", "--resume", str(out), "--quiet"]):
            assert main(argv) == 2
            err = one_line_error(capsys, "optimize")
            assert f"in use by process {proc.pid}" in err, err
        assert proc.poll() is None  # the owner was left alone
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    assert json.loads((out / "run.json").read_text())["config"]["evaluations"] == 5000000
    # kill -9 left its lock file: it blocks nobody, and the next owner removes it
    tiny_run(out, "--force")
    assert leftovers(out) == []


def test_a_stale_lock_file_does_not_block(tmp_path: Path) -> None:
    out = tmp_path / "run"
    out.mkdir()
    (out / FOLDER_LOCK).write_text("999999999\n")  # a lock file nobody holds
    tiny_run(out)
    assert leftovers(out) == []


@pytest.mark.slow
@pytest.mark.parametrize("command", ["resume", "plot", "export-urdf", "export-package",
                                     "explore-html", "view-html", "reproduce"])
def test_every_writer_refuses_an_output_another_process_holds(
    command: str, run_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    figures = tmp_path / "figures"
    cases = {
        "resume": (run_dir / FOLDER_LOCK, ["optimize", "--resume", str(run_dir), "--quiet"]),
        "plot": (figures / FOLDER_LOCK, ["plot", str(run_dir), "--out", str(figures),
                                         "--map-grid", "3"]),
        "export-urdf": (file_lock_path(tmp_path / "h.urdf"),
                        ["export-urdf", "-o", str(tmp_path / "h.urdf")]),
        "export-package": (file_lock_path(tmp_path / "pkg"),
                           ["export-urdf", "--package", str(tmp_path / "pkg")]),
        "explore-html": (file_lock_path(tmp_path / "f.html"),
                         ["explore", str(run_dir), "--html", str(tmp_path / "f.html")]),
        "view-html": (file_lock_path(tmp_path / "v.html"),
                      ["view", "--html", str(tmp_path / "v.html")]),
        "reproduce": (tmp_path / "report" / FOLDER_LOCK,
                      ["reproduce", "--quick", "--quiet", "--out", str(tmp_path / "report")]),
    }
    lock, argv = cases[command]
    lock.parent.mkdir(exist_ok=True)
    capsys.readouterr()
    with held_lock(lock, pid=4242):
        before = sorted(p.name for p in lock.parent.iterdir())
        assert main(argv) == 2
        err = one_line_error(capsys, argv[0])
        assert "in use by process 4242" in err, err
        assert sorted(p.name for p in lock.parent.iterdir()) == before  # nothing written
    assert lock.exists()  # the holder's lock file is not removed by the refused process
