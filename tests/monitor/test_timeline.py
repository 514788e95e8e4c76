"""The monitor's time-ordered records: for any spans, short and long, closed and still open, the records a
question at t finds are exactly those alive at t, each once."""

from hypothesis import given
from hypothesis import strategies as st

from webapp.monitor.timeline import Log, Spans

TIMES = st.floats(min_value=0, max_value=5000, allow_nan=False)
LENGTHS = st.one_of(st.floats(min_value=0, max_value=80), st.floats(min_value=0, max_value=4000))


@given(
    spans=st.lists(st.tuples(TIMES, LENGTHS, st.sampled_from(["added", "closed", "open"])), max_size=60),
    questions=st.lists(st.floats(min_value=-100, max_value=9500, allow_nan=False), min_size=1, max_size=20),
)
def test_spans_find_exactly_the_records_alive_at_t(spans, questions):
    book = Spans[int]()
    alive: dict[int, tuple[float, float]] = {}
    for key, (start, length, how) in enumerate(spans):
        if how == "added":
            book.add(start, start + length, key)
        else:
            book.open(key, start, key)
            if how == "closed":
                book.close(key, start + length)
        alive[key] = (start, float("inf") if how == "open" else start + length)
    for t in questions:
        found = book.at(t)
        assert len(found) == len(set(found))
        assert set(found) == {k for k, (start, end) in alive.items() if start <= t <= end}


@given(st.lists(st.tuples(st.floats(min_value=0, max_value=100, allow_nan=False), st.integers()), max_size=40))
def test_a_log_answers_with_the_entries_up_to_t(entries):
    entries.sort(key=lambda e: e[0])
    log = Log[int]()
    for t, v in entries:
        log.add(t, v)
    for t in [e[0] for e in entries] + [-1.0, 50.5, 101.0]:
        upto = [v for when, v in entries if when <= t]
        assert log.count(t) == len(upto)
        assert log.at(t) == (upto[-1] if upto else None)
        assert log.last(t, 3) == upto[-3:]
