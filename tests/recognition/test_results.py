"""The results table (docs/recognition.md) states the figures the evaluation gives.
`test_the_results_table_states_what_the_evaluation_gives` is a drift check, nothing more: it regenerates the SPL rows on
the shipped first half (fixed seeds) with the code that wrote them and finds every number within 0.005 of the
page's. That the figures are right is shown apart: the metrics they are made of, on cases worked by hand
(`test_the_metrics_on_a_case_worked_by_hand`)."""

from pathlib import Path

import pytest

from webapp.demo import REAL_DATA
from webapp.recognition import results
from webapp.recognition.labels import OPP, OWN
from webapp.recognition.metrics import calibration, metrics
from webapp.recognition.model import UNDECIDED

PAGE = Path(__file__).resolve().parents[2] / "docs" / "recognition.md"  # where the results table stands
CSV = REAL_DATA  # the shipped half (webapp/demo_data), byte for byte the shared data's once decompressed


def test_figures_are_read_from_a_row():
    assert results.figures("| role | first half, 1,233 windows, 12 robots | GK P 0.544 R 0.783, 2.9 % |") == [
        1233,
        12,
        0.544,
        0.783,
        2.9,
    ]
    stated = results.stated(PAGE)
    assert {"recognise", "anticipate", "role (GK / field)", "role (4 classes)"} <= set(stated)


def test_the_results_table_states_what_the_evaluation_gives():
    stated = results.stated(PAGE)
    for row in results.rows(str(CSV), skillcorner=None):
        report = results.evaluate_row(row, 4500.0, 9000.0, 6000.0, lambda _: None)
        made = results.markdown_row(row, report)
        want, got = results.figures(stated[row.label]), results.figures(made)
        assert len(got) == len(want), (made, stated[row.label])
        off = [(w, g) for w, g in zip(want, got, strict=True) if abs(w - g) > 0.005]
        assert off == [], f"{row.label}: docs/recognition.md says {stated[row.label]}; the evaluation gives {made}"


def test_the_metrics_on_a_case_worked_by_hand():
    """Ten windows: 6 GoToOwnGoal, 4 GoToOppGoal. Said: own for 4 of the 6 owns, opp for 1, undecided for 1; opp for
    3 of the 4 opps, own for 1. Own: 4 right of 5 said (P 0.8), 4 of 6 found (R 0.667), F1 2 * 0.8 * 0.667 / 1.467 =
    0.727. Opp: 3 of 4 said (P 0.75), 3 of 4 found (R 0.75), F1 0.75. Macro-F1 (0.727 + 0.75) / 2 = 0.739;
    1 of 10 undecided."""
    truth = [OWN] * 6 + [OPP] * 4
    said = [OWN, OWN, OWN, OWN, OPP, UNDECIDED, OPP, OPP, OPP, OWN]
    m = metrics(truth, said, (OWN, OPP))
    own, opp = m["classes"][OWN], m["classes"][OPP]
    assert (own["precision"], own["recall"]) == (0.8, pytest.approx(4 / 6)) and own["f1"] == pytest.approx(8 / 11)
    assert (opp["precision"], opp["recall"], opp["f1"]) == (0.75, 0.75, 0.75)
    assert m["macro_f1"] == pytest.approx((8 / 11 + 0.75) / 2) and m["undecided"] == 0.1
    assert m["confusion"]["counts"] == [[4, 1, 1], [1, 3, 0]]


def test_the_calibration_error_on_a_case_worked_by_hand():
    """Four windows at confidence 0.9, three of them right (0.75): a gap of 0.15 over 4 of 10; six at 0.6, three
    right (0.5): a gap of 0.1 over 6 of 10. ECE = 0.4 * 0.15 + 0.6 * 0.1 = 0.12."""
    truth = [OWN] * 10
    likeliest = [OWN, OWN, OWN, OPP, OWN, OWN, OWN, OPP, OPP, OPP]  # the four at 0.9, then the six at 0.6
    c = calibration(truth, likeliest, [0.9] * 4 + [0.6] * 6)
    assert c["ece"] == pytest.approx(0.12) and [b["n"] for b in c["bins"]] == [6, 4]
    assert [b["right"] for b in c["bins"]] == [0.5, 0.75]
