"""Loading a closed chain from a URDF and Gepetto's robot.yaml: bounded, data only, and the
generic code imports no robot family."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest
from safety_util import memory_capped

import hexa_pin as hp
from hexa_pin.closedchain import loading
from hexa_pin.closedchain.loading import load_closed_chain, parse_robot_yaml
from hexa_pin.errors import ModelFileError
from hexa_pin.families.hexa.model.pinocchio_model import assemble, build_hexa, in_base_axes

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples" / "hexa60"
#: What the generic folder may import from hexa_pin: itself, the errors, the generic
#: closed-chain algorithms, the bounded file readers and their memory budget.
ALLOWED = ("hexa_pin.closedchain", "hexa_pin.errors", "hexa_pin.closedchain.constrained",
           "hexa_pin.io.inputs", "hexa_pin.io.budget")


def test_closedchain_imports_no_family():
    bad = []
    for path in (ROOT / "hexa_pin" / "closedchain").glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [f"{node.module}.{a.name}" for a in node.names]
                     if isinstance(node, ast.ImportFrom) else [])
            bad += [f"{path.name}: {n}" for n in names
                    if n.startswith("hexa_pin") and not n.startswith(ALLOWED)]
    assert not bad, bad


def test_robot_yaml_keys_are_read():
    spec = parse_robot_yaml("closed_loop: [[a, b], [c, d]]\ntype: [3D, 3d]\n"
                            "name_mot: [m1, m2]\nother: ignored\n")
    assert spec.closed_loop == (("a", "b"), ("c", "d")) and spec.name_mot == ("m1", "m2")
    assert spec.types == ("3d", "3d")


@pytest.mark.parametrize("text, word", [
    ("[1, 2]", "mapping"),
    ("closed_loop: []\nname_mot: [m]", "closed_loop"),
    ("closed_loop: [[a, a]]\nname_mot: [m]", "two frames"),
    ("closed_loop: [[a, b]]\ntype: [6D]\nname_mot: [m]", "point closures"),
    ("closed_loop: [[a, b]]\ntype: [3D, 3D]\nname_mot: [m]", "types"),
    ("closed_loop: [[a, b]]", "name_mot"),
    ("closed_loop: [[a, b]]\nname_mot: [m, m]", "twice"),
    ("closed_loop: [[a, b]]\nname_mot: !!python/object/apply:os.system [echo]", "YAML"),
])
def test_a_bad_robot_yaml_names_its_fault(text, word):
    with pytest.raises(ModelFileError, match=word):
        parse_robot_yaml(text)


def test_oversized_files_are_refused_before_reading(tmp_path, monkeypatch):
    monkeypatch.setattr(loading, "MAX_URDF_BYTES", 100)
    with pytest.raises(ModelFileError, match="over the cap of 100 bytes"):
        load_closed_chain(EXAMPLE / "hexa.urdf", EXAMPLE / "robot.yaml")
    with pytest.raises(ModelFileError, match="cannot read"):
        load_closed_chain(tmp_path / "none.urdf", EXAMPLE / "robot.yaml")


def test_a_device_is_refused_unopened():
    """A size check from stat alone passed /dev/zero (size 0), which was then read until
    memory ran out (the reader is `hexa_pin.io.inputs.read_bytes`; its FIFO case, which would
    block an in-process test if it regressed, is tests/test_inputs.py's, in a subprocess)."""
    with memory_capped(), pytest.raises(ModelFileError,
                                        match="character device, not a regular file"):
        load_closed_chain(Path("/dev/zero"), EXAMPLE / "robot.yaml")


def test_the_loaded_chain_is_the_hexas_own_in_base_axes():
    chain = load_closed_chain(EXAMPLE / "hexa.urdf", EXAMPLE / "robot.yaml")
    hexa = build_hexa(hp.Design.from_gamma(hp.PAPER_DESIGN_60))
    assert chain.model.nq == hexa.model.nq
    assert np.array_equal(chain.model.gravity.linear, hexa.model.gravity.linear)
    assert in_base_axes is loading.in_base_axes  # the old name still works
    q = assemble(hexa, [0.01, 0.0, 0.3])
    from hexa_pin.closedchain import constrained as cc

    assert np.max(np.abs(cc.closure_residual(chain, q))) < 1e-12


def test_the_examples_files_are_design_60s(tmp_path):
    from hexa_pin.families.hexa.battery_model import write_battery_files

    urdf, closures = write_battery_files(hp.Design.from_gamma(hp.PAPER_DESIGN_60), tmp_path)
    for fresh in (urdf, closures):
        shipped = EXAMPLE / fresh.name
        assert shipped.read_text() == fresh.read_text(), (
            f"{shipped} is stale: rewrite it with hexa_pin.families.hexa.battery_model."
            "write_battery_files(Design.from_gamma(PAPER_DESIGN_60), 'examples/hexa60', "
            "force=True)")


def test_the_mjcf_written_from_urdf_and_closures_reloads_with_its_loops():
    mujoco = pytest.importorskip("mujoco")
    from hexa_pin.closedchain.mujoco_route import mjcf_spec

    xml = mjcf_spec(EXAMPLE / "hexa.urdf", EXAMPLE / "robot.yaml").to_xml()
    model = mujoco.MjModel.from_xml_string(xml)
    assert model.neq == 6 and xml.count("<connect") == 6
    assert model.nv == load_closed_chain(EXAMPLE / "hexa.urdf", EXAMPLE / "robot.yaml").model.nv
