"""Helpers shared by several test modules (imported as a plain module, like `tolerances`).

conftest.py keeps the fixtures only; what a test calls lives here.
"""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.paper import PAPER_LOWER, PAPER_UPPER

#: The scripts of tools/, which some tests import or run.
TOOLS = Path(__file__).resolve().parents[1] / "tools"

SVG = "{http://www.w3.org/2000/svg}"


def assert_close(actual, expected, rel: float, what: str = "") -> None:
    """max|a - e| <= rel * max|e| (per call), with a message giving both numbers."""
    a, e = np.asarray(actual, float), np.asarray(expected, float)
    assert a.shape == e.shape, f"{what}: shapes {a.shape} != {e.shape}"
    scale = max(float(np.max(np.abs(e))), np.finfo(float).tiny)
    err = float(np.max(np.abs(a - e))) / scale
    assert err <= rel, f"{what}: relative error {err:.3e} > {rel:.1e}"


def sample_poses(design: Design, rng: np.random.Generator, count: int, tilt_deg: float = 0.0):
    """Reachable, regular poses in the paper's cube, optionally tilted up to `tilt_deg`."""
    from hexa_pin.families.hexa.geometry import Geometry
    from hexa_pin.families.hexa.kinematics import leg_state
    from hexa_pin.indices import regular_mask

    pos = rng.uniform([-0.05, -0.05, 0.25], [0.05, 0.05, 0.35], size=(4 * count, 3))
    if tilt_deg > 0:
        axis = rng.normal(size=(4 * count, 3))
        axis /= np.linalg.norm(axis, axis=1, keepdims=True)
        angle = np.deg2rad(rng.uniform(0, tilt_deg, size=(4 * count, 1)))
        rot = Rotation.from_rotvec(axis * angle).as_matrix()
    else:
        rot = np.broadcast_to(np.eye(3), (4 * count, 3, 3)).copy()
    geom = Geometry.of(design)
    ok = regular_mask(geom, leg_state(geom, pos, rot))
    pos, rot = pos[ok][:count], rot[ok][:count]
    assert len(pos) == count, "not enough reachable poses sampled"
    return pos, rot


def paper_box_gammas(n: int, seed: int) -> np.ndarray:
    """(n, 5) design vectors drawn uniformly in the paper's ranges (eq. 65), θ_P in degrees."""
    return np.random.default_rng(seed).uniform(PAPER_LOWER, PAPER_UPPER, (n, 5))


def svg_counts(path, gid: str, tag: str = "use") -> list[int]:
    """Per group with id `gid` in an SVG file, how many `tag` elements it holds."""
    root = ET.parse(path).getroot()
    return [len(list(g.iter(SVG + tag))) for g in root.iter(SVG + "g") if g.get("id") == gid]


def write_front(folder: Path, gammas: Sequence[Sequence[float]], layout: str = "radial",
                config: dict | None = None) -> Path:
    """A finished run folder whose front holds `gammas` in rank order (run.json, pareto.csv);
    its η and θ_B columns are placeholders, as the commands reading a design ignore them."""
    folder.mkdir()
    (folder / "run.json").write_text(json.dumps({"config": config or {}, "layout": layout}))
    lines = ["rank,eta_J,eta_M,r_B,r_P,theta_P_deg,l1,l2,theta_B_deg"] + [
        f"{k},0.4,0.07," + ",".join(repr(float(v)) for v in g) + ",30.0"
        for k, g in enumerate(gammas, start=1)
    ]
    (folder / "pareto.csv").write_text("\n".join(lines) + "\n")
    return folder


def hypervolume_2d(F, ref: Sequence[float]) -> float:
    """Area dominated by the points F (n, 2), both objectives minimised, up to `ref`: swept
    along the first objective, the height at each step the best second objective so far.
    Shares nothing with pymoo's HV, which the package uses."""
    pts = np.asarray(F, float).reshape(-1, 2)
    pts = pts[np.all(pts < np.asarray(ref, float), axis=1)]
    pts = pts[np.argsort(pts[:, 0], kind="stable")]
    ends = np.append(pts[1:, 0], ref[0])
    heights = ref[1] - np.minimum.accumulate(pts[:, 1])
    return float(np.sum((ends - pts[:, 0]) * heights))


def stub_problem(**kw: object):
    """The optimisation problem on the analytic stub evaluator (tests/optim_stub.py)."""
    from optim_stub import StubSettings, evaluate

    from hexa_pin.optim import HexaProblem

    return HexaProblem(evaluator=evaluate, settings=StubSettings(), **kw)  # type: ignore[arg-type]
