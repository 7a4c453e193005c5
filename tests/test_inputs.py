"""Bounded input files (issue 31 item 5): every file read from a user's path has a size cap,
is a regular file (a FIFO or a device is refused before it is opened), and is parsed with
bounded nesting, aliases and integers; each reproduction is one line, exit 2."""

from __future__ import annotations

import io
import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from safety_util import memory_capped, one_line_error, tiny_run

from hexa_pin.cli import main
from hexa_pin.errors import ModelFileError
from hexa_pin.io.inputs import (
    MAX_DEPTH,
    MAX_YAML_BYTES,
    load_json,
    load_yaml,
    npz_arrays,
    read_bytes,
)

#: Seconds within which a refused file must be refused: the billion laughs took 52 s and
#: 3.4 GB before; a bound costs milliseconds, this leaves room for a loaded machine.
FAST_S = 5.0
#: Seconds a fresh hexa-pin process may take to refuse a file (imports on a loaded machine).
PROCESS_S = 60.0
#: Seconds a process interrupted in a parse may take to end.
INTERRUPT_S = 30.0

TASK = Path("tools/tasks/paper_cube.yaml")
LAUGHS = "\n".join(["a: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol]"] + [
    f"{b}: &{b} [{', '.join(['*' + a] * 9)}]" for a, b in zip("abcdefgh", "bcdefghi", strict=True)])


def _task_with(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "task.yaml"
    path.write_text(text)
    return path


def _cycle_error(capsys, task: Path) -> str:
    assert main(["cycle", "--task", str(task)]) == 2
    return one_line_error(capsys, "cycle")


def test_dev_zero_as_a_task_is_refused(capsys):
    err = _cycle_error(capsys, Path("/dev/zero"))
    assert "character device, not a regular file" in err


def test_a_fifo_with_no_writer_is_refused_without_blocking(tmp_path):
    """In a process with a timeout: a reader that opens the FIFO would wait forever."""
    fifo = tmp_path / "task.yaml"
    os.mkfifo(fifo)
    try:
        proc = subprocess.run([sys.executable, "-m", "hexa_pin.cli", "cycle", "--task",
                               str(fifo)], capture_output=True, text=True, timeout=PROCESS_S)
    except subprocess.TimeoutExpired:
        pytest.fail(f"hexa-pin cycle --task FIFO still waited after {PROCESS_S} s")
    err = proc.stderr.strip()
    assert proc.returncode == 2 and err.count("\n") == 0, err
    assert "FIFO, not a regular file" in err


def test_read_bytes_caps_the_size(tmp_path):
    big = tmp_path / "big.yaml"
    big.write_bytes(b"#" * (MAX_YAML_BYTES + 1))
    with pytest.raises(ModelFileError, match="over the cap of 1 MiB"):
        read_bytes(big, "task file", MAX_YAML_BYTES)


def test_billion_laughs_is_refused_fast_in_one_short_line(tmp_path, capsys):
    t0 = time.monotonic()
    err = _cycle_error(capsys, _task_with(tmp_path, f"{LAUGHS}\npath: *i\n"))
    assert time.monotonic() - t0 < FAST_S
    assert "refused: more than 64 aliases" in err and len(err) < 300


def test_many_aliases_are_refused(tmp_path):
    text = "a: &a 1\nb: [" + ", ".join(["*a"] * 100) + "]\n"
    with pytest.raises(ModelFileError, match="more than 64 aliases"):
        load_yaml(text, "t.yaml")


def test_a_few_aliases_expanding_to_millions_are_refused():
    """25 doublings are 50 aliases (under the alias cap) and 2**25 values once expanded."""
    text = "a0: &a0 [x, x]\n" + "".join(f"a{i}: &a{i} [*a{i - 1}, *a{i - 1}]\n"
                                        for i in range(1, 26))
    t0 = time.monotonic()
    with pytest.raises(ModelFileError, match="more than 1,000,000 values once its aliases"):
        load_yaml(text, "t.yaml")
    assert time.monotonic() - t0 < FAST_S


def test_an_alias_bomb_gives_a_short_message(tmp_path, capsys):
    """The alias bomb's message was 92 MB: a value is named, cut to a few dozen characters."""
    long_name = "name: [" + ", ".join(["x" * 50] * 1000) + "]"
    text = re.sub(r"^name: .*$", long_name, TASK.read_text(), flags=re.M)
    err = _cycle_error(capsys, _task_with(tmp_path, text))
    assert len(err) < 300 and "name=" in err


@pytest.mark.parametrize("text", ["[" * 200_000, "a: " + "[" * 100_000, "{a: " * 50_000])
def test_deep_yaml_is_refused_without_recursion_error(text):
    with pytest.raises(ModelFileError, match=f"nested more than {MAX_DEPTH} levels"):
        load_yaml(text, "t.yaml")


def test_a_5000_digit_integer_is_one_line(tmp_path, capsys):
    text = TASK.read_text().replace("mass_kg: 0.5", "mass_kg: " + "9" * 5000)
    err = _cycle_error(capsys, _task_with(tmp_path, text))
    assert "integer of 5000 digits" in err and len(err) < 300


def test_json_depth_and_integers_are_bounded():
    for text in ("[" * 200_000, "[" * 100 + "]" * 100):
        with pytest.raises(ModelFileError, match="nested more than"):
            load_json(text, "run.json")
    with pytest.raises(ModelFileError, match="integer of 5000 digits"):
        load_json("9" * 5000, "run.json")
    assert load_json('{"a": [1, {"b": 2.5}]}', "run.json") == {"a": [1, {"b": 2.5}]}


def test_too_many_waypoints_are_refused_before_the_path_is_built(tmp_path, capsys):
    rows = ", ".join(["[0.0, 0.0, 0.3]"] * 2001)
    text = TASK.read_text().split("path:")[0] + (
        f"path:\n  waypoints_m: [{rows}]\n  blend_m: 0.0\nmotor:\n"
        "  peak_torque_Nm: 38\n  max_speed_rad_s: 31.4\n")
    err = _cycle_error(capsys, _task_with(tmp_path, text))
    assert "2001 rows, over the cap of 2000" in err


def _npz(**arrays: np.ndarray) -> bytes:
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    return buf.getvalue()


def test_npz_declared_shapes_are_checked_before_reading():
    """An .npz member whose header declares 10**12 rows (and holds none) is refused from the
    header: numpy would allocate the declared shape before reading the data."""
    import zipfile

    header = io.BytesIO()
    np.lib.format.write_array_header_1_0(
        header, {"descr": "<f8", "fortran_order": False, "shape": (10**12, 5)})
    forged = io.BytesIO()
    with zipfile.ZipFile(forged, "w") as zf:
        zf.writestr("X.npy", header.getvalue())
    with pytest.raises(ModelFileError, match=r"declare 3.73e\+04 GiB, over the cap of 1 GiB"):
        npz_arrays(forged.getvalue(), "checkpoint.npz")
    assert npz_arrays(_npz(X=np.zeros((4, 5))), "checkpoint.npz")["X"].shape == (4, 5)


def test_npz_of_objects_is_refused():
    data = _npz(X=np.array([{"a": 1}], dtype=object))
    with pytest.raises(ModelFileError, match="pickle"):
        npz_arrays(data, "checkpoint.npz")


@pytest.fixture(scope="module")
def finished(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tiny_run(tmp_path_factory.mktemp("bounded") / "run")


@pytest.fixture
def run_dir(finished: Path, tmp_path: Path) -> Path:
    """A copy of the finished run, marked running so that a resume reads its checkpoint."""
    out = tmp_path / "run"
    out.mkdir()
    for name in ("run.json", "pareto.csv", "history.csv"):
        (out / name).write_bytes((finished / name).read_bytes())
    doc = json.loads((out / "run.json").read_text())
    doc["status"] = "running"
    (out / "run.json").write_text(json.dumps(doc))
    (out / "checkpoint.npz").write_bytes(b"PK")
    return out


def _replace(path: Path, text: str | None = None, link: str | None = None) -> None:
    path.unlink()
    if link is not None:
        path.symlink_to(link)
    else:
        path.write_text(text or "")


def _run_commands(run: Path, tmp: Path) -> list[list[str]]:
    return [["indices", "--from", str(run), "--rank", "1"],
            ["cycle", "--from", str(run), "--rank", "1", "--task", str(TASK)],
            ["explore", str(run), "--html", str(tmp / "x.html")],
            ["optimize", "--resume", str(run), "--quiet"]]


def test_run_json_of_deep_nesting_is_one_line_in_every_reader(run_dir, tmp_path, capsys):
    _replace(run_dir / "run.json", "[" * 200_000)
    for args in _run_commands(run_dir, tmp_path):
        assert main(args) == 2, args
        err = one_line_error(capsys, args[0])
        assert "nested more than" in err, (args, err)


@pytest.mark.parametrize("name", ["run.json", "pareto.csv", "checkpoint.npz"])
def test_run_files_linked_to_dev_zero_are_refused(run_dir, tmp_path, capsys, name):
    _replace(run_dir / name, link="/dev/zero")
    commands = _run_commands(run_dir, tmp_path)
    if name == "checkpoint.npz":
        commands = commands[3:]  # only a resume reads the checkpoint
    elif name == "pareto.csv":
        commands = commands[:3]  # a resume rewrites the front; the others read it
    for args in commands:
        with memory_capped():
            code = main(args)
        err = capsys.readouterr().err.strip()
        assert code == 2 and err.count("\n") == 0, (args, err)
        assert "character device, not a regular file" in err, (args, err)


def test_ctrl_c_stops_a_long_parse(tmp_path):
    """The largest task file allowed is parsed in pure Python; Ctrl-C during it exits 130."""
    rows = "".join(f"  - [{i * 1e-7:.17f}, 0.00000000000000001, 0.3]\n" for i in range(15_000))
    big = tmp_path / "big.yaml"
    big.write_text(f"# {'x' * 60}\n" * 10 + f"path:\n  blend_m: 0\n  waypoints_m:\n{rows}")
    assert big.stat().st_size < MAX_YAML_BYTES
    code = ("import sys, hexa_pin.io.inputs as i; sys.stdout.write('go\\n'); sys.stdout.flush();"
            f"\nwhile True: i.load_yaml(open({str(big)!r}).read(), 'big')")
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE)
    assert proc.stdout is not None and proc.stdout.readline() == b"go\n"
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    try:
        proc.wait(INTERRUPT_S)
    finally:
        proc.kill()
    assert proc.returncode != 0 and b"KeyboardInterrupt" in proc.stderr.read()


def test_json_written_by_hexa_pin_reads_back():
    doc = {"config": {"seed": 2**128 - 1, "x": [0.1, -2e-9]}, "history": [[1, 2.5]]}
    assert load_json(json.dumps(doc), "run.json") == doc
