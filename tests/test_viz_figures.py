"""Figures are drawn from the data they are given: point counts and values read back."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import svg_counts

from hexa_pin.errors import InvalidInputError
from hexa_pin.families.hexa.design import Design
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60
from hexa_pin.indices import settings_for
from hexa_pin.indices.maps import plane_maps
from hexa_pin.viz import figures


@pytest.fixture(scope="module")
def maps():
    d = Design.from_gamma(PAPER_DESIGN_60, layout="tangential", mode="plus")
    return plane_maps(d, settings_for(d), n=5)


def test_front_points_equal_data_and_file(tmp_path):
    rng = np.random.default_rng(3)
    ej, em = rng.uniform(0.3, 0.5, 17), rng.uniform(0.05, 0.08, 17)
    paper_pts = rng.uniform(size=(9, 2))
    fig = figures.front_figure(ej, em, paper_pts, paper_pts[:4])
    assert figures.plotted_points(fig, "front") == 17
    assert figures.plotted_points(fig, "paper_table2") == 9
    assert figures.plotted_points(fig, "ours_table2") == 4
    offsets = next(c for c in fig.axes[0].collections if c.get_gid() == "front").get_offsets()
    np.testing.assert_array_equal(np.asarray(offsets), np.column_stack([ej, em]))
    png, svg = figures.save(fig, tmp_path / "front")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert svg_counts(svg, "front") == [17]
    assert svg_counts(svg, "paper_table2") == [9]


def test_parameter_figure_two_panels_of_the_front():
    v = np.linspace(0.15, 0.3, 6)
    fig = figures.parameter_figure("r_B", v, ("a", v * 2), ("b", v * 3))
    assert figures.plotted_points(fig, "front") == 12
    labels = [ax.get_xlabel() for ax in fig.axes]
    assert all("[m]" in s for s in labels)
    np.testing.assert_array_equal(np.asarray(fig.axes[1].collections[0].get_offsets())[:, 1],
                                  v * 3)


@pytest.mark.slow
def test_map_figure_shows_the_maps_values(maps, tmp_path):
    fig = figures.map_figure(maps, "inv_kJ")
    meshes = [c for ax in fig.axes for c in ax.collections if c.get_gid() == "map"]
    assert len(meshes) == 3
    for mesh, plane in zip(meshes, maps.inv_kJ, strict=True):
        np.testing.assert_array_equal(np.asarray(mesh.get_array()).ravel(), plane.T.ravel())
    _, svg = figures.save(fig, tmp_path / "map")
    assert svg_counts(svg, "map", "path") == [25, 25, 25]


def test_an_unknown_map_index_is_an_invalid_input_error(maps):
    with pytest.raises(InvalidInputError, match="inv_kX"):
        figures.map_figure(maps, "inv_kX")


def test_hypervolume_figure(tmp_path):
    fig = figures.hypervolume_figure([150, 2330, 4510], [0.0, 0.01, 0.02])
    assert figures.plotted_points(fig, "hypervolume") == 3
    assert "evaluations" in fig.axes[0].get_xlabel()
    _, svg = figures.save(fig, tmp_path / "hv")
    assert svg_counts(svg, "hypervolume") == [3]


def test_same_data_same_svg(tmp_path):
    """No timestamps in the files: the same figure twice gives identical bytes."""
    a = figures.save(figures.hypervolume_figure([1, 2], [0.1, 0.2]), tmp_path / "a", ("svg",))
    b = figures.save(figures.hypervolume_figure([1, 2], [0.1, 0.2]), tmp_path / "b", ("svg",))
    assert a[0].read_bytes() == b[0].read_bytes()
