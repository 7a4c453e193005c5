"""`hexa-pin verify --model FILE.py:NAME`: the battery from the command line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from hexa_pin.cli import main

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "hexa_model.py"


def test_the_readmes_example_passes_with_json(capsys):
    code = main(["verify", "--model", f"{EXAMPLE}:Design60", "--poses", "3", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and out["passed"] is True
    names = [r["name"] for r in out["rows"]]
    assert names[:3] == ["closure", "jacobian", "jacobian_fd"]
    for row in out["rows"]:
        assert {"name", "worst", "tolerance", "passed", "worst_pose"} <= row.keys()


def test_a_failing_row_exits_1(tmp_path, capsys):
    wrong = tmp_path / "wrong.py"
    wrong.write_text(
        f"import importlib.util\n"
        f"spec = importlib.util.spec_from_file_location('ex', {str(EXAMPLE)!r})\n"
        "ex = importlib.util.module_from_spec(spec); spec.loader.exec_module(ex)\n"
        "class Wrong(ex.Design60):\n"
        "    def inverse_kinematics(self, x, R):\n"
        "        return super().inverse_kinematics(x, R)[..., [1, 0, 2, 3, 4, 5]]\n")
    code = main(["verify", "--model", f"{wrong}:Wrong", "--poses", "2"])
    out = capsys.readouterr().out
    assert code == 1 and "FAILED: closure" in out


@pytest.mark.slow
@pytest.mark.parametrize("spec, word", [
    ("nofile.py:X", "no file"),
    ("{example}", "FILE.py:NAME"),
    ("{example}:NotThere", "defines no"),
    ("{yaml}:X", "not a Python file"),
    ("{raises}:X", "raised RuntimeError"),
    ("{broken}:Broken", "ZeroDivisionError"),
])
def test_bad_model_options_are_one_line_exit_2(tmp_path, capsys, spec, word):
    (tmp_path / "robot.yaml").write_text("closed_loop: []\n")
    (tmp_path / "raises.py").write_text("raise RuntimeError('boom')\n")
    (tmp_path / "broken.py").write_text(
        f"import importlib.util\n"
        f"spec = importlib.util.spec_from_file_location('ex', {str(EXAMPLE)!r})\n"
        "ex = importlib.util.module_from_spec(spec); spec.loader.exec_module(ex)\n"
        "class Broken(ex.Design60):\n"
        "    def mass_matrix(self, x, R):\n"
        "        return 1 / 0\n")
    text = spec.format(example=EXAMPLE, yaml=tmp_path / "robot.yaml",
                       raises=tmp_path / "raises.py", broken=tmp_path / "broken.py")
    code = main(["verify", "--model", text])
    err = capsys.readouterr().err
    assert code == 2 and word in err and len(err.strip().splitlines()) == 1


def test_hexa_design_options_are_refused_with_model(capsys):
    code = main(["verify", "--model", f"{EXAMPLE}:Design60", "--gamma", "0.2,0.15,120,0.25,0.4"])
    err = capsys.readouterr().err
    assert code == 2 and "--gamma" in err and len(err.strip().splitlines()) == 1


_SUBCLASS = ("import importlib.util\n"
             "import numpy as np\n"
             "spec = importlib.util.spec_from_file_location('ex', {example!r})\n"
             "ex = importlib.util.module_from_spec(spec); spec.loader.exec_module(ex)\n"
             "class Bad(ex.Design60):\n")


@pytest.mark.parametrize("body, word", [
    ("    def inverse_kinematics(self, x, R):\n        return 'abc'\n",
     "inverse_kinematics returned str"),
    ("    def inverse_kinematics(self, x, R):\n        return np.zeros((len(x), 5))\n",
     "returned shape"),
    ("    dof = 6.7\n", "dof=6.7"),
    ("    def inverse_kinematics(self, x, R):\n        raise SystemExit(0)\n",
     "SystemExit"),
])
def test_a_model_s_bad_outputs_are_one_line_exit_2(tmp_path, capsys, body, word):
    bad = tmp_path / "bad.py"
    bad.write_text(_SUBCLASS.format(example=str(EXAMPLE)) + body)
    assert main(["verify", "--model", f"{bad}:Bad", "--poses", "2"]) == 2
    err = capsys.readouterr().err
    assert word in err and len(err.strip().splitlines()) == 1, err


def test_a_file_that_exits_is_refused_not_a_silent_success(tmp_path, capsys):
    quits = tmp_path / "quits.py"
    quits.write_text("import sys\nsys.exit(0)\n")
    assert main(["verify", "--model", f"{quits}:X"]) == 2
    assert "SystemExit" in capsys.readouterr().err


@pytest.mark.parametrize("extra", [["--orientations", "5"], ["--designs", "2"],
                                   ["--family", "delta"], ["--lumped"]])
def test_options_the_battery_would_ignore_are_refused(capsys, extra):
    assert main(["verify", "--model", f"{EXAMPLE}:Design60", *extra]) == 2
    assert "drop" in capsys.readouterr().err
