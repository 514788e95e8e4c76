"""Matching's reading of argument values: a quoted text read without the parser is read as the parser reads it."""

from hypothesis import given
from hypothesis import strategies as st

from webapp.monitor.matching import QUOTED, parsed
from webapp.society import language as lang

TEXT = st.text(st.characters(blacklist_categories=("Cs",)), max_size=12)


@given(st.one_of(TEXT.map(lambda s: f"'{s}'"), TEXT, TEXT.map(lambda s: f"'{s}"), TEXT.map(lambda s: f" '{s}' ")))
def test_a_quoted_text_is_read_as_the_parser_reads_it(value):
    try:
        expected = lang.parse_formula(value)
    except lang.NormSyntaxError:
        expected = lang.Str(value)
    parsed.cache_clear()
    assert parsed(value) == expected
    if QUOTED.fullmatch(value):
        assert parsed(value) == lang.Str(value[1:-1])
