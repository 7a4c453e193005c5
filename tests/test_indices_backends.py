"""`global_indices` on the compiled kernel (its default) against the numpy reference
(`backend="numpy"`): every figure, per-pose array and margin, over workspaces with and
without tilts, both layouts and modes, both interference readings, poses out of reach."""

from __future__ import annotations

import numpy as np
import pytest

from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.constraints import ConstraintLimits
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60
from hexa_pin.families.hexa.workspace import Workspace
from hexa_pin.indices import IndexSettings, global_indices, settings_for

#: The kernel against the reference, per pose: 1e-10 is the kernel's own bar (its SVDs and
#: the reference's LAPACK agree to ~1e-13 on the Hexa's matrices).
BACKEND_TOL = 1e-10


def _cases() -> list[tuple[Design, IndexSettings, Workspace | None]]:
    out = []
    for layout in ("radial", "tangential"):
        for mode in ("minus", "plus"):
            d = Design.from_gamma(PAPER_DESIGN_60, layout, mode)
            out.append((d, settings_for(d, grid=4), None))
    d = Design.from_gamma((0.2, 0.12, 100.0, 0.2, 0.35), "tangential")
    out.append((d, settings_for(d, grid=3, max_tilt_deg=8.0, tilt_steps=3,
                                limits=ConstraintLimits(interference="paper")), None))
    # poses out of reach and near the base: irregular poses score 0 on both
    out.append((d, settings_for(d), Workspace.box((-0.5, -0.5, 0.0), (0.5, 0.5, 0.8), 5)))
    out.append((d, settings_for(d, mass_model="paper", length=0.3, dynamic_length=0.2), None))
    return out


@pytest.mark.parametrize("case", range(len(_cases())))
def test_kernel_and_reference_agree(case):
    design, settings, ws = _cases()[case]
    fast = global_indices(design, ws, settings)
    ref = global_indices(design, ws, settings, backend="numpy")
    for name in ("eta_J", "eta_M", "min_inv_kJ", "max_inv_kJ", "min_inv_kM", "max_inv_kM"):
        assert abs(getattr(fast, name) - getattr(ref, name)) < BACKEND_TOL, name
    assert np.max(np.abs(fast.inv_kJ - ref.inv_kJ)) < BACKEND_TOL
    assert np.max(np.abs(fast.inv_kM - ref.inv_kM)) < BACKEND_TOL
    assert list(fast.margins) == list(ref.margins)
    for name in ref.margins:
        assert np.max(np.abs(fast.pose_margins[name] - ref.pose_margins[name])) < BACKEND_TOL, name
    assert fast.feasible == ref.feasible and fast.failing == ref.failing
    assert fast.failing_poses == ref.failing_poses


def test_the_cases_cover_what_they_claim():
    # a test that cannot fail is a defect: the cases include infeasible and unreachable poses
    scored = [global_indices(d, ws, s, backend="numpy") for d, s, ws in _cases()]
    assert any(r.margins["reach"] < 0 for r in scored)
    assert any(np.any(r.inv_kJ == 0.0) for r in scored)
    assert any(r.workspace.rotations is not None for r in scored)


def test_unknown_backend_is_refused():
    with pytest.raises(InvalidInputError, match="backend='gpu'"):
        global_indices(Design.from_gamma(PAPER_DESIGN_60), backend="gpu")
