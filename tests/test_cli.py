"""What every `hexa-pin` subcommand shares: its exit statuses and its argument checks."""

import subprocess
import sys

import pytest
from helpers import TOOLS

from hexa_pin.cli import EXIT_PIPE_CLOSED, main


@pytest.mark.parametrize("command", [["verify"], ["optimize", "--out"], ["reproduce", "--out"]])
def test_a_negative_seed_is_one_line_exit_2_and_writes_nothing(capsys, tmp_path, command):
    argv = [*command, str(tmp_path / "out")] if command[-1] == "--out" else command
    assert main([*argv, "--seed", "-1"]) == 2
    err = capsys.readouterr().err
    assert "-1 must be" in err and ">= 0" in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "out").exists()


def test_an_unknown_option_before_any_command_is_named(capsys):
    assert main(["--bogus"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == "hexa-pin: error: unrecognized option --bogus: give a COMMAND first (see " \
        "hexa-pin --help)"
    assert main(["--version"]) == 0


@pytest.mark.parametrize("command", ["indices", "verify", "plot"])
def test_an_unknown_option_names_its_subcommand(capsys, command):
    assert main([command, "RUN", "--bogus"] if command == "plot" else [command, "--bogus"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (f"hexa-pin {command}: error: unrecognized arguments: --bogus "
                   f"(see hexa-pin {command} --help)")


@pytest.mark.slow
@pytest.mark.parametrize(
    "command",
    [
        ["-m", "hexa_pin.cli", "indices", "--grid", "3", "--json"],
        [str(TOOLS / "mjcf_agreement.py"), "--designs", "0", "--poses", "2"],
    ],
    ids=["cli", "tool"],
)
def test_a_reader_closing_the_pipe_early_gets_no_traceback(command):
    # The read end is closed before the command writes, so its first write meets EPIPE for sure.
    proc = subprocess.Popen(
        [sys.executable, *command],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    assert proc.stdout is not None and proc.stderr is not None
    proc.stdout.close()
    err = proc.stderr.read().decode()
    assert proc.wait() == EXIT_PIPE_CLOSED, err
    assert err == "", err


#: Packages every command but its own run can do without: together ~0.4 s of start-up.
HEAVY_AT_STARTUP = ("pinocchio", "pymoo", "scipy.spatial", "matplotlib", "meshcat", "mujoco")


def test_help_loads_no_heavy_package():
    # blocked, an import of any of them fails: `--help` (and so every command's parser) must
    # stay clear of them, or each call pays their import before doing anything
    code = (
        "import sys\n"
        f"for name in {HEAVY_AT_STARTUP!r}: sys.modules[name] = None\n"
        "from hexa_pin.cli import main\n"
        "sys.exit(main(['--help']))\n"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert "reproduce" in run.stdout and "optimize" in run.stdout
