"""Golden values from the paper: Table 7 and the section 4.2 prototype.

Tolerances are those of issue 2, set from what the paper allows: take-off mass 1 %
(Table 7 rounds to 0.1 kg), hover power 3.5 % (the Table 4 fit gives 1.5-3 % more than
the measured map the authors used, paper-notes), payload 1.5 kg (module masses are
shown only as bar charts), capacities inside 7-10 Ah/kW (section 3.3); prototype payloads
0.5 kg ("up to 15 kg", "up to 10 kg").
"""

import pytest

from app.catalogue.reproduce import reproduce_prototype, reproduce_table7


@pytest.fixture(scope="module")
def table7(catalogue):
    return reproduce_table7(catalogue)


def test_all_nine_rows(table7):
    assert [(r["setup"], r["n_rotors"]) for r in table7] == [
        (f"Setup {s}", n) for s in (2, 4, 6) for n in (4, 6, 8)]


@pytest.mark.parametrize("row", range(9))
def test_table7_row(table7, row):
    r = table7[row]
    paper, computed = r["paper"], r["computed"]
    assert computed["m_kg"] == pytest.approx(paper["m_kg"], rel=0.01)
    assert computed["p_hover_kw"] == pytest.approx(paper["p_hover_kw"], rel=0.035)
    assert computed["m_pl_kg"] == pytest.approx(paper["m_pl_kg"], abs=1.5)
    assert computed["cap_ah"] == paper["cap_ah"]
    assert 7.0 <= computed["capacity_ratio_ah_per_kw"] <= 10.0


def test_fit_gives_more_hover_power_than_the_paper(table7):
    # paper-notes: the Table 4 inverse is 1.5-3 % above Table 7's P_hover.
    assert all(0.0 < r["deviation"]["p_hover_pct"] < 3.5 for r in table7)


def test_prototype_payloads(catalogue):
    result = reproduce_prototype(catalogue)
    assert result["one_battery"]["payload_capacity_kg"] == pytest.approx(15.0, abs=0.5)
    assert result["two_batteries"]["payload_capacity_kg"] == pytest.approx(10.0, abs=0.5)
    # The energy module masses of section 4.2 come out of eq. 26: 5.6 kg and 10.8 kg.
    assert result["one_battery"]["empty_kg"] == pytest.approx(8.7 + 5.6 + 0.35 + 1.3)
    assert result["two_batteries"]["empty_kg"] == pytest.approx(8.7 + 10.8 + 0.35 + 1.3)
