"""The message requirements at their edges."""

import pytest

from webapp.coach import checks
from webapp.society.spec import load_society

THESIS, SPL = load_society("thesis"), load_society("spl-2014")


def verdicts(society, text, t=100.0, previous=None):
    return {c.name: c.verdict for c in checks.check_message(society, text, t, previous)}


@pytest.mark.parametrize(
    ("text", "ok"), [("a" * 20, True), ("a" * 21, False), ("ä" * 10, True), ("a" * 19 + "ä", False)]
)
def test_size_in_utf8_bytes(text, ok):
    # "ä" takes 2 bytes: 19 + 2 = 21 crosses the limit of 20 with 20 characters
    assert verdicts(THESIS, text)["size"] is ok


def test_the_2014_rule_set_allows_40_bytes():
    assert verdicts(SPL, "a" * 40)["size"] and not verdicts(SPL, "a" * 41)["size"]


@pytest.mark.parametrize(
    ("text", "ok", "reason"),
    [
        ("go left", True, "no digits"),
        ("two", False, "spells out a number: two"),
        ("2", False, "digit 2"),
        ("Twenty", False, "twenty"),
        ("fiftyfive up", False, "fiftyfive"),
        ("someone", True, "no digits"),
        ("attack ⅔", True, "no digits"),  # a vulgar fraction is not a decimal digit
    ],
)
def test_no_numbers(text, ok, reason):
    check = checks.no_numbers(text)
    assert check.verdict is ok and reason in check.reason


@pytest.mark.parametrize(
    ("text", "ok"), [("press left", True), ("\x07\x07", False), ("go\x1bnow", False), ("!!! ???", False), ("", False)]
)
def test_human_readable(text, ok):
    assert checks.human_readable(text).verdict is ok


def test_the_text_ends_at_the_first_nul():
    assert checks.cut_at_nul("left\x00\x01\x02garbage") == "left"


@pytest.mark.parametrize(("gap", "ok"), [(9.9, False), (10.0, True), (25, True)])
def test_interval(gap, ok):
    check = checks.interval(100 + gap, 100.0, 10.0)
    assert check.verdict is ok
    assert checks.interval(5.0, None, 10.0).verdict


def test_delivery_delay_is_deterministic_and_within_the_rule_set():
    assert checks.delivery_delay(THESIS, 7) == 0
    delays = [checks.delivery_delay(SPL, i) for i in range(1, 50)]
    assert all(3 <= d <= 6 for d in delays) and len(set(delays)) > 10
    # deterministic per message: the fraction of id * 2654435761 / 2**32, Knuth's multiplicative hash, is the
    # fractional part of id times the golden ratio's 0.6180339887: 0.618, 0.236, 0.854 for ids 1-3, so 3 s plus
    # 3 s times each
    assert delays[:3] == [4.85, 3.71, 5.56]
