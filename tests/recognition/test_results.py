"""The README's results table states the figures the evaluation gives: regenerated on the shared first half
(fixed seeds), every number of every SPL row agrees with the README within 0.005."""

from pathlib import Path

import pytest

from tests.conftest import SHARED_DATA
from webapp.recognition import results

README = Path(__file__).resolve().parents[2] / "README.md"
CSV = SHARED_DATA / "spl-rc2023-bhuman-htwk" / "first-half.csv"
needs_data = pytest.mark.skipif(not CSV.exists(), reason=f"the match data is absent: {CSV} (shared/data)")


def test_figures_are_read_from_a_row():
    assert results.figures("| role | first half, 1,233 windows, 12 robots | GK P 0.544 R 0.783, 2.9 % |") == [
        1233,
        12,
        0.544,
        0.783,
        2.9,
    ]
    stated = results.stated(README)
    assert {"recognise", "anticipate", "role (GK / field)", "role (4 classes)"} <= set(stated)


@needs_data
def test_the_readme_states_what_the_evaluation_gives():
    stated = results.stated(README)
    for row in results.rows(str(CSV), skillcorner=None):
        report = results.evaluate_row(row, 4500.0, 9000.0, 6000.0, lambda _: None)
        made = results.markdown_row(row, report)
        want, got = results.figures(stated[row.label]), results.figures(made)
        assert len(got) == len(want), (made, stated[row.label])
        off = [(w, g) for w, g in zip(want, got, strict=True) if abs(w - g) > 0.005]
        assert off == [], f"{row.label}: the README says {stated[row.label]}; the evaluation gives {made}"
