"""Matching's reading of argument values: a quoted text read without the parser is read as the parser reads it;
and an event's plan, kept per shape, is always the one for the contracts it is asked under."""

from hypothesis import given
from hypothesis import strategies as st

from tests.synthetic import AGENTS, CONTRACTS
from webapp.monitor.fold import EventView
from webapp.monitor.matching import QUOTED, EventPlan, Matcher, parsed
from webapp.society import language as lang
from webapp.society.spec import load_society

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


CONTRACT_SETS = [dict(CONTRACTS), dict(CONTRACTS, b2="defender"), dict(CONTRACTS, b2="attacker", b3="defender")]
SHAPES = [
    ("h1", "decide-penalty", {"robot": "b2", "violation": "pushing", "penalty": "standardRemovalPenalty"}),
    ("b6", "send-message", {"receiver": "h4", "message": None}),  # a coach message: its text is opaque
    ("h4", "inform", {"receiver": "Robots", "content": "'ready'"}),
]


@given(st.lists(st.tuples(st.sampled_from(range(len(SHAPES))), st.sampled_from(range(3)), TEXT), max_size=40))
def test_an_events_plan_is_the_one_made_for_its_shape_under_the_contracts_it_is_asked_under(script):
    """Plans are kept per abstract shape (`Matcher.shape`: opaque values as tokens) and contracts: whatever came
    before, an event's plan is the one `make` gave for an event of its shape under the very contracts it is asked
    under, and a repeat under the contracts the shape met last makes none."""
    matcher = Matcher(load_society())
    matcher.learn([], AGENTS)
    made: list[tuple[int | None, int]] = []

    def make(event: EventView, roles) -> EventPlan:
        made.append((matcher.shape(event), id(roles)))
        return EventPlan((), frozenset(), (), (), frozenset({f"{matcher.shape(event)}|{id(roles)}"}))

    last: dict[int | None, int] = {}
    for seq, (shape, contracts, text) in enumerate(script):
        actor, act, args = SHAPES[shape]
        event = EventView(seq, float(seq), actor, act, {k: text if v is None else v for k, v in args.items()})
        roles = CONTRACT_SETS[contracts]
        abstract = matcher.shape(event)
        before = len(made)
        plan = matcher.plan(event, roles, make)
        assert plan.about == {f"{abstract}|{id(roles)}"}
        if last.get(abstract) == id(roles):
            assert len(made) == before  # the same shape under the same contracts as last time: no new plan
        last[abstract] = id(roles)
