"""A run folder is data: loading it never runs anything it names or holds. A crafted pickle
checkpoint, an .npz holding pickled objects and a run.json naming a module to import are
refused in one line, their payloads never run."""

from __future__ import annotations

import hashlib
import json
import pickle
from pathlib import Path

import numpy as np
import pytest
from safety_util import one_line_error, tiny_run

from hexa_pin.cli import main
from hexa_pin.optim.folder import load_config


class _Payload:
    """Unpickling this creates `marker`: proof that a file was unpickled."""

    def __init__(self, marker: Path) -> None:
        self.marker = marker

    def __reduce__(self):
        return (open, (str(self.marker), "w"))


@pytest.fixture(scope="module")
def finished(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tiny_run(tmp_path_factory.mktemp("ckpt") / "run")


def _copy(run: Path, to: Path) -> Path:
    to.mkdir()
    for name in ("run.json", "pareto.csv", "history.csv"):
        (to / name).write_bytes((run / name).read_bytes())
    return to


def test_a_pickle_checkpoint_is_never_unpickled(finished, tmp_path, capsys) -> None:
    out, marker = _copy(finished, tmp_path / "run"), tmp_path / "payload-ran"
    payload = pickle.dumps(_Payload(marker))
    # the header the pickled format carried, right for this run: only loading stops it
    header = b"hexa-pin checkpoint v1\n" + load_config(out).digest().encode() + b"\n"
    header += hashlib.sha256(payload).hexdigest().encode() + b"\n"
    (out / "checkpoint.pkl").write_bytes(header + payload)
    assert main(["optimize", "--resume", str(out), "--quiet"]) == 2
    assert not marker.exists()
    err = one_line_error(capsys, "optimize")
    assert "checkpoint.pkl" in err and "never loaded" in err and "--force" in err, err
    assert (out / "checkpoint.pkl").read_bytes() == header + payload  # left as is


def test_an_npz_checkpoint_holding_objects_is_refused(finished, tmp_path, capsys) -> None:
    out, marker = _copy(finished, tmp_path / "run"), tmp_path / "payload-ran"
    objects = np.array([_Payload(marker)], dtype=object)
    np.savez(out / "checkpoint.npz", X=objects, eta_J=objects, eta_M=objects, margins=objects,
             meta=np.frombuffer(b"{}", dtype=np.uint8))
    assert main(["optimize", "--resume", str(out), "--quiet"]) == 2
    assert not marker.exists()
    assert "pickled objects" in one_line_error(capsys, "optimize")


def _module(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A module `evil_mod` on sys.path that leaves a marker when imported."""
    marker = tmp_path / "imported"
    (tmp_path / "evil_mod.py").write_text(
        f"open({str(marker)!r}, 'w').close()\n"
        "def evaluate(g, s): raise SystemExit('ran')\n"
        "class Settings: pass\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    return marker


@pytest.mark.parametrize("names", [
    {"evaluator": "evil_mod:evaluate", "settings_factory": "evil_mod:Settings"},  # old format
    {"evaluator": "evil_mod:evaluate"},
])
def test_run_json_naming_a_module_imports_nothing(names, finished, tmp_path, monkeypatch,
                                                  capsys) -> None:
    marker = _module(tmp_path, monkeypatch)
    out = _copy(finished, tmp_path / "run")
    doc = json.loads((out / "run.json").read_text())
    doc["config"].update(names)
    doc.pop("config_hash")
    doc["status"] = "running"  # a resume without a checkpoint starts the run afresh
    (out / "run.json").write_text(json.dumps(doc))
    for argv in (["indices", "--from", str(out), "--rank", "1"],
                 ["plot", str(out), "--map-grid", "3"],
                 ["optimize", "--resume", str(out), "--quiet"]):
        capsys.readouterr()
        code = main(argv)
        assert not marker.exists(), argv
        assert code == 2
        err = one_line_error(capsys, argv[0])
        assert "evil_mod" in err and ("import" in err or "registered" in err), err


def test_a_run_json_of_the_old_format_naming_the_indices_still_reads(finished, tmp_path,
                                                                       capsys) -> None:
    out = _copy(finished, tmp_path / "run")
    doc = json.loads((out / "run.json").read_text())
    doc["config"].pop("evaluator")
    doc["config"]["evaluator"] = "hexa_pin.indices:evaluate_gammas"
    doc["config"]["settings_factory"] = "hexa_pin.indices:IndexSettings"
    doc["config_hash"] = hashlib.sha256(json.dumps(doc["config"], sort_keys=True,
                                                   separators=(",", ":")).encode()).hexdigest()
    (out / "run.json").write_text(json.dumps(doc))
    assert main(["indices", "--from", str(out), "--rank", "1", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["poses"] == 8
