"""`hexa-pin plot`: the figures of a run of the quick report (conftest's `quick`), bad input."""

from __future__ import annotations

import shutil

import pytest
from helpers import svg_counts

from hexa_pin.cli import main
from hexa_pin.viz.figures import FORMATS


@pytest.mark.slow
def test_plot_writes_figures_for_a_run(quick, tmp_path, capsys):
    _, out, doc = quick
    name = next(n for n, r in doc["runs"].items() if r["archive_size"] > 0)
    dest = tmp_path / "figs"
    assert main(["plot", str(out / "runs" / name), "--out", str(dest), "--rank", "1",
                 "--map-grid", "3"]) == 0
    written = sorted(p.name for p in dest.iterdir())
    assert f"fig06_front.{FORMATS[0]}" in written and "fig11_l2.svg" in written
    assert svg_counts(dest / "fig13_inv_kM.svg", "map", "path") == [9, 9, 9]

@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["plot", "no/such/run"], "no/such/run"),
        (["plot", "{run}", "--rank", "100000"], "--rank 100000"),
        (["plot", "{run}", "--gamma", "1,2"], "--gamma"),
        (["plot", "{run}", "--map-grid", "100000"],
         "over the cap of 268435 (half of hexa_pin.io.budget's, as a workspace); use at most 299"),
        (["plot", "{run}", "--out", "{file}"], "cannot make the folder"),
        (["plot", "{binary}"], "is not a UTF-8 CSV file"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(quick, tmp_path, capsys, argv, needle):
    _, out, doc = quick
    name = next(n for n, r in doc["runs"].items() if r["archive_size"] > 0)
    a_file = tmp_path / "a_file"
    a_file.write_text("")
    binary = tmp_path / "binary"  # a run folder whose front is not text
    shutil.copytree(out / "runs" / name, binary)
    (binary / "pareto.csv").write_bytes(bytes(range(128, 256)))
    subs = {"{run}": str(out / "runs" / name), "{file}": str(a_file), "{binary}": str(binary)}
    for key, value in subs.items():
        argv = [a.replace(key, value) for a in argv]
    capsys.readouterr()
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and needle in err, err
