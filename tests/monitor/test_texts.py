"""An obligation's words: written once per rule with a slot for each bound value and filled in, they read exactly
as when written out with the values, for every monitored norm of every rule set and any bindings."""

from hypothesis import given, settings
from hypothesis import strategies as st

from tests.synthetic import AGENTS, CONTRACTS
from webapp.monitor.fold import EventView, Monitor
from webapp.monitor.rules import compiled_for
from webapp.monitor.wording import filled_texts, rule_texts
from webapp.society.spec import load_society

RULE_SETS = ["thesis", "spl-2014", "spl-2023"]
VALUES = st.one_of(
    st.sampled_from([*AGENTS, "h-ref", "Robots", "Players", "standardRemovalPenalty", "Pushing", "pickup(b4)"]),
    st.text(st.sampled_from("ab 1'\t\x02,()"), min_size=0, max_size=8),  # spaces, edges, quotes, a slot's mark
    st.just("tip 12"),
)


@st.composite
def cases(draw):
    rule_set = draw(st.sampled_from(RULE_SETS))
    rules = [r for r in compiled_for(rule_set).rules if r.aims]
    rule = draw(st.sampled_from(rules))
    names = sorted(rule.variables | set(rule.aim_variables) | {"B", "m"})
    keys = draw(st.lists(st.sampled_from(names), unique=True, max_size=4))
    return rule_set, rule, {k: draw(VALUES) for k in keys}


@settings(max_examples=300, deadline=None)
@given(cases())
def test_filled_words_read_as_written_out(case):
    rule_set, rule, bindings = case
    matcher = Monitor(load_society(rule_set), CONTRACTS, AGENTS).matcher
    texts: dict = {}
    expected = rule_texts(matcher, rule, bindings, CONTRACTS)
    assert filled_texts(matcher, rule, bindings, CONTRACTS, texts) == expected
    assert filled_texts(matcher, rule, bindings, CONTRACTS, texts) == expected  # and from the kept slots


def test_each_robot_timer_obligation_names_its_own_robot():
    """A robot timer's rule is made for one robot (the robot in its aim) and shares its id with the others: the
    words written for one robot are never read for another."""
    monitor = Monitor(load_society("thesis"), CONTRACTS, AGENTS)
    for seq, (t, robot) in enumerate([(0.0, "b2"), (0.5, "b1"), (0.7, "b3")], 1):
        monitor.apply(EventView(seq, t, robot, "fall", {}))
    monitor.apply(EventView(4, 30.0, "h1", "walk", {"to": "center"}))
    timers = [o for o in monitor.state(30.0).obligations.active if o.norm.startswith("timer:")]
    assert sorted(o.bindings["robot"] for o in timers if o.norm == "timer:fallen") == ["b1", "b2", "b3"]
    for o in timers:
        assert f"decide-penalty({o.bindings['robot']}," in o.aims[0]
        assert [m.args["robot"] for m in o.missing] == [o.bindings["robot"]]
