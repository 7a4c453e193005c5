"""`hexa-pin reproduce --quick` end to end (conftest's `quick`): files, data, resume, bad input."""

from __future__ import annotations

import csv
import json
import shutil
from dataclasses import replace

import pytest
from helpers import svg_counts

from hexa_pin.cli import main
from hexa_pin.families.hexa import paper
from hexa_pin.report import compare
from hexa_pin.report.reproduce import QUICK, ReproduceOptions, check_out_dir


def _rows(path) -> int:
    with path.open(newline="") as handle:
        return sum(1 for _ in csv.reader(handle)) - 1


def test_quick_reproduce_writes_every_file(quick):
    code, out, doc = quick
    assert code == 0
    for name in ("REPORT.md", "report.json"):
        assert (out / name).stat().st_size > 0
    assert set(doc["figures"]) == {f"{lay}-{mode}-{i}-pairs" for lay, mode in compare.LAYOUT_MODES
                                   for i in ("all", "paper")}
    for files in doc["figures"].values():
        assert any(f.endswith("fig06_front.png") for f in files)
        assert any(f.endswith("fig13_inv_kM.svg") for f in files)
        for f in files:
            assert (out / f).stat().st_size > 0, f
    report = (out / "REPORT.md").read_text()
    for files in doc["figures"].values():
        for f in files:
            if f.endswith(".png"):
                assert f"]({f})" in report


def test_figures_are_drawn_from_the_run(quick):
    _, out, doc = quick
    for name in doc["figures"]:
        run_dir, fig_dir = out / "runs" / name, out / "figures" / name
        front = _rows(run_dir / "pareto.csv")
        assert svg_counts(fig_dir / "fig06_front.svg", "front") == [front]
        assert svg_counts(fig_dir / "fig06_front.svg", "paper_table2") == [len(paper.TABLE2)]
        assert svg_counts(fig_dir / "hypervolume.svg", "hypervolume") == [
            _rows(run_dir / "history.csv")]
        n = QUICK.map_grid
        assert svg_counts(fig_dir / "fig12_inv_kJ.svg", "map", "path") == [n * n] * 3
        if front:
            assert svg_counts(fig_dir / "fig07_r_B.svg", "front") == [front, front]


def test_report_numbers_come_from_the_run(quick):
    _, out, doc = quick
    from hexa_pin.indices import IndexSettings

    rows = compare.table2("tangential", "plus", compare.variant("baseline"),
                          IndexSettings(grid=QUICK.grid))
    stored = doc["comparisons"]["tangential-plus"]["table2"]["baseline"]
    assert [r["eta_J"] for r in stored] == [r.eta_J for r in rows]
    report = (out / "REPORT.md").read_text()
    assert f"| 60 | 0.4493 | {rows[4].eta_J:.4f} |" in report
    assert doc["verify"]["passed"] and doc["verify"]["poses"] >= 1
    for name, run in doc["runs"].items():
        assert run["evaluations"] >= QUICK.evaluations
        assert run["archive_size"] == _rows(out / "runs" / name / "pareto.csv")
        if run["archive_size"]:
            with (out / "runs" / name / "pareto.csv").open(newline="") as handle:
                first = next(csv.DictReader(handle))
            assert run["selected"][0]["eta_J"] == float(first["eta_J"])
            assert f"| 1 | {float(first['eta_J']):.4f} |" in report


def test_refuses_to_overwrite_a_report(quick, capsys):
    _, out, _ = quick
    capsys.readouterr()
    assert main(["reproduce", "--quick", "--quiet", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--force" in err
    check_out_dir(out, replace(ReproduceOptions(preset=QUICK), force=True))  # allowed


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["--seed", "-1", "--out", "{out}"], "--seed"),
        (["--out", "{file}/sub"], "cannot make the folder"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, argv, needle):
    a_file = tmp_path / "a_file"
    a_file.write_text("")
    argv = [a.replace("{file}", str(a_file)).replace("{out}", str(tmp_path / "r")) for a in argv]
    assert main(["reproduce", "--quick", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and needle in err, err
    assert not (tmp_path / "r").exists()


#: One layout-mode and one set of pairs, seeded: `one_layout`'s report, made again by
#: test_same_seed_same_report.
ONE_LAYOUT = ["reproduce", "--quick", "--quiet", "--layout", "tangential", "--mode", "plus",
              "--interference", "paper", "--workers", "1", "--seed", "7"]


@pytest.fixture(scope="module")
def one_layout(tmp_path_factory):
    out = tmp_path_factory.mktemp("repro") / "one"
    assert main([*ONE_LAYOUT, "--out", str(out)]) == 0
    return out, json.loads((out / "report.json").read_text())


@pytest.mark.slow
def test_one_layout_mode_and_interference(one_layout, tmp_path):
    made, doc = one_layout
    assert list(doc["checks"]) == ["tangential-plus"]
    assert list(doc["runs"]) == ["tangential-plus-paper-pairs"]
    assert doc["runs"]["tangential-plus-paper-pairs"]["config"]["settings"]["limits"][
        "interference"] == "paper"
    assert doc["runs"]["tangential-plus-paper-pairs"]["config"]["seed"] == 7
    assert doc["verify"]["designs"] >= 2  # the model is checked in every layout-mode it can be
    assert "radial-minus" not in (made / "REPORT.md").read_text()
    # --force replaces the report and leaves no run or figure folder of the old one
    out = tmp_path / "one"
    shutil.copytree(made, out)  # the fixture's report stays as made
    argv = ["reproduce", "--quick", "--quiet", "--layout", "radial", "--mode", "minus",
            "--interference", "all", "--workers", "1", "--out", str(out), "--force"]
    assert main(argv) == 0
    assert sorted(p.name for p in (out / "runs").iterdir()) == [
        "radial-minus-all-pairs", "radial-minus-all-pairs-default-algorithm"]
    assert sorted(p.name for p in (out / "figures").iterdir()) == ["radial-minus-all-pairs"]


def _stable(doc):
    """The report document without what varies between identical runs (times, date)."""
    doc = json.loads(json.dumps(doc))
    doc.pop("wall_time_s"), doc.pop("created_utc")
    for run in doc["runs"].values():
        run.pop("wall_time_s"), run["default_algorithm"].pop("wall_time_s")
    return doc


@pytest.mark.slow
def test_same_seed_same_report(one_layout, tmp_path):
    _, first = one_layout
    out = tmp_path / "again"
    assert main([*ONE_LAYOUT, "--out", str(out)]) == 0
    assert _stable(json.loads((out / "report.json").read_text())) == _stable(first)


@pytest.mark.slow
def test_an_interrupted_report_continues_to_the_same_result(quick, tmp_path):
    from hexa_pin.errors import ModelFileError
    from hexa_pin.report.reproduce import reproduce

    _, _, whole = quick
    out = tmp_path / "report"
    # three of the quick report's eight runs (each with its default-algorithm twin), each made
    # as there (a run's configuration is its layout, mode, pairs, seed and preset alone): one
    # finished, one cut, one not begun
    layout_modes = (("tangential", "plus"), ("tangential", "minus"), ("radial", "minus"))
    opts = ReproduceOptions(preset=QUICK, workers=1, layout_modes=layout_modes,
                            interferences=("paper",))
    names = [f"{lay}-{mode}-paper-pairs" for lay, mode in layout_modes]

    def ctrl_c_midway(stage: str, done: int, total: int) -> None:
        # Raised after the second run's first iteration and its checkpoint.
        if stage == "optimise" and (out / "runs" / names[1] / "history.csv").exists():
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        reproduce(out, opts, ctrl_c_midway)
    assert not (out / "report.json").exists()
    states = [json.loads((out / "runs" / n / "run.json").read_text())["status"]
              for n in names[:2]]
    assert states == ["finished", "running"] and not (out / "runs" / names[2]).exists()
    with pytest.raises(ModelFileError, match="unfinished report"):
        check_out_dir(out, replace(opts, seed=2))
    doc = reproduce(out, opts)
    assert sorted(doc["runs"]) == sorted(names)
    for name, run in doc["runs"].items():
        for key in ("evaluations", "archive_size", "hypervolume", "front"):
            assert run[key] == whole["runs"][name][key], (name, key)
            twin = whole["runs"][name]["default_algorithm"]
            assert run["default_algorithm"][key] == twin[key], (name, key)


def test_reproduce_interrupted_says_how_to_continue(monkeypatch, tmp_path, capsys):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr("hexa_pin.report.reproduce.reproduce", interrupted)
    assert main(["reproduce", "--quick", "--quiet", "--out", str(tmp_path / "r")]) == 130
    assert "the same command again continues it" in capsys.readouterr().err


def test_each_table1_run_has_the_default_algorithm_beside_it(quick):
    from hexa_pin.optim.config import default_algorithm

    _, out, doc = quick
    report = (out / "REPORT.md").read_text()
    assert "`hexa-pin optimize`'s default algorithm" in report
    for name, run in doc["runs"].items():
        twin, mine = run["default_algorithm"], run["config"]
        assert (mine["algorithm"], mine["algorithm_params"]) == ("bees", QUICK.algorithm_params)
        assert (twin["config"]["algorithm"], twin["config"]["algorithm_params"]) == \
            default_algorithm(QUICK.evaluations)
        for key in ("evaluations", "seed", "settings", "lower", "upper"):
            assert twin["config"][key] == mine[key], (name, key)
        assert _rows(out / twin["run_dir"] / "pareto.csv") == twin["archive_size"]
        (row,) = [line for line in report.splitlines()
                  if line.startswith(f"| {name} | {run['evaluations']} |")]
        assert row.endswith(f"| {twin['archive_size']} | {twin['hypervolume']:.5f} |"), row
