"""`hexa_pin.families.hexa.paper`: the paper's numbers, each copy of them agreeing with the
others."""

from hexa_pin.families.hexa import paper
from hexa_pin.families.hexa.paper import PAPER_DESIGN_60


def test_paper_data_is_self_consistent():
    assert [r.rank for r in paper.TABLE2] == [1, 2, 3, 59, 60, 61, 118, 119, 120]
    assert paper.map_design().gamma == PAPER_DESIGN_60  # two copies of the paper's numbers
    eta_j = [r.eta_J for r in paper.TABLE2]
    assert eta_j == sorted(eta_j)  # Table 2 is sorted by eta_J
    assert paper.table2_ranges()["eta_M"] == (0.0695, 0.0802)
