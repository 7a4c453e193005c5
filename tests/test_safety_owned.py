"""`--force` never destroys a run or a user's files: an output named as one of a run's own
files is refused, `--force` or not; a package's `--force` replaces only the files its
manifest lists and deletes nothing."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from helpers import TOOLS, write_front
from safety_util import one_line_error

from hexa_pin.cli import main
from hexa_pin.families.hexa.model.package import MARK, PACKAGE_FILES
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60
from hexa_pin.io.files import OWN_FILES
from hexa_pin.io.package_files import MANIFEST

GAMMA = ",".join(repr(float(v)) for v in PAPER_DESIGN_60)
TASK = str(TOOLS / "tasks" / "paper_cube.yaml")


def test_the_own_files_are_the_run_s_and_the_report_s() -> None:
    from hexa_pin.optim.folder import RUN_FILES
    from hexa_pin.report.reproduce import JSON_FILE, REPORT_FILE

    assert dict(OWN_FILES) == {"run": tuple(RUN_FILES), "report": (REPORT_FILE, JSON_FILE)}


@pytest.mark.parametrize(("name", "argv"), [
    ("run.json", ["workspace", "--gamma", GAMMA, "--html", "OUT"]),
    ("pareto.csv", ["explore", "RUN", "--html", "OUT"]),
    ("history.csv", ["view", "--html", "OUT"]),
    ("checkpoint.npz", ["cycle", "--gamma", GAMMA, "--task", TASK, "--plot", "OUT"]),
    ("pareto.csv", ["workspace", "--gamma", GAMMA, "--plot", "OUT"]),
    ("run.json", ["export-urdf", "--gamma", GAMMA, "-o", "OUT"]),
    ("history.csv", ["export-urdf", "--gamma", GAMMA, "-o", "x.urdf", "--mjcf", "OUT"]),
])
def test_an_output_over_a_run_s_own_file_is_refused_even_with_force(
        name: str, argv: list[str], tmp_path: Path, capsys) -> None:
    run = write_front(tmp_path / "run", [PAPER_DESIGN_60])
    (run / "history.csv").write_text("iteration,evaluations,archive_size,hypervolume\n")
    (run / "checkpoint.npz").write_bytes(b"PK\x03\x04")
    before = {p.name: p.read_bytes() for p in run.iterdir()}
    out = run / name
    argv = [str(out) if a == "OUT" else str(run) if a == "RUN" else
            str(run / a) if a == "x.urdf" else a for a in argv]
    capsys.readouterr()
    assert main([*argv, "--force"]) == 2
    err = one_line_error(capsys, argv[0])
    assert f"own {name}" in err and "--force or not" in err, err
    assert {p.name: p.read_bytes() for p in run.iterdir()} == before  # the run is intact


def test_a_file_of_that_name_elsewhere_is_still_an_output(tmp_path: Path) -> None:
    assert main(["export-urdf", "--gamma", GAMMA, "-o", str(tmp_path / "run.json")]) == 0


def _export(folder: Path, *extra: str) -> int:
    return main(["export-urdf", "--gamma", GAMMA, "--package", str(folder), *extra])


def test_package_force_keeps_what_is_not_ours(tmp_path: Path, capsys) -> None:
    folder = tmp_path / "pkg"
    assert _export(folder) == 0
    listed = json.loads((folder / MANIFEST).read_text())["files"]
    assert sorted(listed) == sorted(PACKAGE_FILES)
    (folder / "meshes").mkdir()  # the user's: an empty folder, a note, a file in ours
    (folder / "launch" / "nested").mkdir(parents=True)
    (folder / "notes.txt").write_text("mine")
    (folder / "urdf" / "mine.urdf").write_text("<robot name='mine'/>")
    (folder / "README.md").write_text("stale")  # ours: replaced
    assert _export(folder, "--force") == 0
    assert (folder / "meshes").is_dir() and (folder / "launch" / "nested").is_dir()
    assert (folder / "notes.txt").read_text() == "mine"
    assert (folder / "urdf" / "mine.urdf").read_text() == "<robot name='mine'/>"
    assert (folder / "README.md").read_text() != "stale"
    capsys.readouterr()
    assert _export(folder) == 2  # without --force: refused
    assert "--force" in one_line_error(capsys, "export-urdf")


def test_package_force_refuses_a_user_s_file_where_it_would_write(tmp_path: Path,
                                                                   capsys) -> None:
    folder = tmp_path / "pkg"
    assert _export(folder) == 0
    manifest = folder / MANIFEST
    note = json.loads(manifest.read_text())
    note["files"].remove("urdf/hexa.urdf")  # not ours: the user's own URDF is there
    manifest.write_text(json.dumps(note))
    (folder / "urdf" / "hexa.urdf").write_text("<robot name='theirs'/>")
    before = {p: p.read_bytes() for p in folder.rglob("*") if p.is_file()}
    capsys.readouterr()
    assert _export(folder, "--force") == 2
    assert "'urdf/hexa.urdf' is not a file hexa-pin wrote" in one_line_error(capsys,
                                                                             "export-urdf")
    assert {p: p.read_bytes() for p in folder.rglob("*") if p.is_file()} == before


def test_a_marked_package_xml_without_our_manifest_is_not_ours(tmp_path: Path,
                                                                capsys) -> None:
    folder = tmp_path / "pkg"
    (folder / "urdf").mkdir(parents=True)
    (folder / "docs").mkdir()
    (folder / "package.xml").write_text(f"<?xml version='1.0'?>\n{MARK}\n<package/>\n")
    (folder / "urdf" / "hexa.urdf").write_text("<robot name='theirs'/>")
    capsys.readouterr()
    assert _export(folder, "--force") == 2
    assert MANIFEST in one_line_error(capsys, "export-urdf")
    assert (folder / "urdf" / "hexa.urdf").read_text() == "<robot name='theirs'/>"
    assert (folder / "docs").is_dir()


def test_a_symbolic_link_inside_a_package_is_refused(tmp_path: Path, capsys) -> None:
    folder = tmp_path / "pkg"
    assert _export(folder) == 0
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (folder / "mjcf" / "hexa.xml").unlink()
    (folder / "mjcf").rmdir()
    (folder / "mjcf").symlink_to(elsewhere)
    capsys.readouterr()
    assert _export(folder, "--force") == 2
    one_line_error(capsys, "export-urdf")
    assert list(elsewhere.iterdir()) == []


def test_a_folder_of_the_user_s_holding_none_of_the_files_is_written_into(
        tmp_path: Path) -> None:
    folder = tmp_path / "pkg"
    (folder / "meshes").mkdir(parents=True)
    (folder / "notes.txt").write_text("mine")
    assert _export(folder) == 0  # nothing of anyone's replaced: no --force needed
    assert (folder / "notes.txt").read_text() == "mine" and (folder / "meshes").is_dir()
    assert "notes.txt" not in json.loads((folder / MANIFEST).read_text())["files"]


def test_a_package_is_not_written_into_a_run_folder(tmp_path: Path, capsys) -> None:
    run = write_front(tmp_path / "run", [PAPER_DESIGN_60])
    before = sorted(p.name for p in run.iterdir())
    capsys.readouterr()
    assert _export(run, "--force") == 2
    assert "is a run folder" in one_line_error(capsys, "export-urdf")
    assert sorted(p.name for p in run.iterdir()) == before


def test_a_package_of_another_robot_is_not_half_replaced(tmp_path, capsys):
    # a Delta package, then the Hexa's --force into it: it would keep the Delta's URDF listed
    pkg = tmp_path / "pkg"
    assert main(["export-urdf", "--family", "delta", "--package", str(pkg)]) == 0
    before = {p: p.read_bytes() for p in pkg.rglob("*") if p.is_file()}
    assert main(["export-urdf", "--package", str(pkg), "--force"]) == 2
    assert "urdf/delta.urdf" in capsys.readouterr().err
    assert {p: p.read_bytes() for p in pkg.rglob("*") if p.is_file()} == before
