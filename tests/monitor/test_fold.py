"""The fold on a long synthetic match: fast answers agree with reading every record, incremental agrees with
a replay, and the answer at a past t does not depend on what came after."""

from collections import Counter

import pytest

from tests.synthetic import AGENTS, CONTRACTS, events
from webapp.monitor.fold import EventView, Monitor, fold
from webapp.society.spec import load_society

SOCIETY = load_society()


@pytest.fixture(scope="module")
def long_match():
    evs = events(6000)
    m = Monitor(SOCIETY, CONTRACTS, AGENTS)
    for e in evs:
        m.apply(e)
    return evs, m


def _brute(m: Monitor, t: float) -> dict:
    obs = Counter(o.status(t) for o in m.norms.instances if o.created_at <= t)
    scenes = Counter(s.model(t).status for s in m.scenes.instances if s.started_at <= t)
    return {
        "obligations_active": obs["active"],
        "obligations_violated": obs["violated"],
        "obligations_fulfilled": obs["fulfilled"],
        "scenes_in_progress": scenes["in progress"],
        "scenes_incomplete": scenes["incomplete"],
        "scenes_complete": scenes["complete"],
    }


def test_counts_and_lists_agree_with_reading_every_record(long_match):
    evs, m = long_match
    for t in [evs[i].t + d for i in (10, 500, 2222, 4000, 5999) for d in (0, 0.05, 7.3)]:
        state = m.state(t, limit=100000)
        assert state.counts.model_dump() == _brute(m, t), t
        active_ids = sorted(o.id for o in state.obligations.active)
        assert active_ids == sorted(o.id for o in m.norms.instances if o.created_at <= t and o.status(t) == "active")


@pytest.mark.parametrize("limit", [1, 3, 40])
def test_the_scenes_are_at_most_limit_in_progress_first_then_the_newest_that_ended(long_match, limit):
    evs, m = long_match
    for t in [evs[i].t + 0.05 for i in (10, 700, 2500, 5999)]:
        shown = m.state(t, limit=limit).scenes
        every = m.state(t, limit=100000).scenes
        assert len(shown) <= limit and [s.id for s in shown] == sorted(s.id for s in shown)
        going = [s for s in every if s.status == "in progress"]
        ended = sorted(
            (s for s in every if s.status != "in progress"),
            key=lambda s: (
                s.completed_at if s.completed_at is not None else m.scenes.instances[s.id - 1].superseded_at,
                s.id,
            ),
        )
        want_going = going[-limit:]
        want_ended = ended[len(ended) - (limit - len(want_going)) :] if limit > len(want_going) else []
        assert [s.id for s in shown] == sorted(s.id for s in want_going + want_ended)


def test_incremental_and_replay_agree(long_match):
    evs, m = long_match
    replay = fold(SOCIETY, CONTRACTS, AGENTS, evs)
    for t in (evs[100].t, evs[3000].t, evs[-1].t):
        assert replay.state(t) == m.state(t)


def test_the_past_does_not_depend_on_the_future(long_match):
    evs, m = long_match
    cut = evs[2500].t
    earlier = fold(SOCIETY, CONTRACTS, AGENTS, [e for e in evs if e.t <= cut])
    assert earlier.state(cut) == m.state(cut)


def test_every_scene_type_and_violations_appear(long_match):
    _, m = long_match
    state = m.state(limit=100000)
    played = {s.scene for s in state.scenes if s.status == "complete"}
    assert {
        "penalty-decision",
        "apply-penalty",
        "maintain-robots",
        "request-decision",
        "apply-request",
        "message-tactics",
        "communicate-coach-message",
        "help-FP",
        "kick-off",
        "standard-removal-penalty",
    } <= played
    assert {v.norm for v in state.violations} >= {"N1", "coach.norms[2]"}


@pytest.mark.parametrize("rule_set", ["thesis", "spl-2014", "spl-2023"])
def test_a_game_state_is_never_read_as_a_text_no_rule_names(rule_set):
    """An event's plan is shared by every event that differs only in values no rule names (a message's text): the
    game's states are named by the game's rules, so announcing one after a text of the same shape still counts."""
    society = load_society(rule_set)
    m = Monitor(society, CONTRACTS, AGENTS)
    rules = m.rules.game
    receiver = sorted(rules.state_receivers)[0]
    gc_op = next(a for a, r in CONTRACTS.items() if r == "GC-op")
    announced = [*reversed(rules.states)]  # the initial state last, after others
    seen = []
    for seq, phase in enumerate(announced, 1):
        m.apply(EventView(2 * seq, 10.0 * seq, gc_op, rules.state_act, {"receiver": receiver, "content": "'no rule'"}))
        m.apply(
            EventView(2 * seq + 1, 10.0 * seq, gc_op, rules.state_act, {"receiver": receiver, "content": f"'{phase}'"})
        )
        seen.append(m.state(10.0 * seq).clock.phase)
    assert seen == announced
