"""The monitor's acceptance cases (N1: IF DONE(h-ref, decide-penalty(b, ...)) THEN OBLIGED(a-ref, apply-penalty(b, ...)
BEFORE 10 s)), and the semantics of HOUSE.md's "Monitor semantics"."""

from tests.synthetic import AGENTS, CONTRACTS
from webapp.monitor.fold import EventView, Monitor, fold
from webapp.society.spec import load_society

SOCIETY = load_society()
OFFENSIVE = CONTRACTS


class Match:
    def __init__(self, society=SOCIETY):
        self.events: list[EventView] = []
        self.society = society

    def add(self, t, actor, act, **args):
        self.events.append(EventView(len(self.events) + 1, float(t), actor, act, args))
        return self

    def decide(self, t, robot):
        return self.add(t, "h1", "decide-penalty", robot=robot, violation="Pushing", penalty="standardRemovalPenalty")

    def apply(self, t, robot, who="h2"):
        return self.add(t, who, "apply-penalty", robot=robot, penalty="standardRemovalPenalty")

    def monitor(self) -> "Dumped":
        return Dumped(fold(self.society, OFFENSIVE, AGENTS, self.events))


class Dumped:
    """The monitor's typed answers as plain values, to compare field by field."""

    def __init__(self, monitor: Monitor):
        self.monitor = monitor

    def state(self, t=None, limit: int = 200) -> dict:
        return self.monitor.state(t, limit=limit).model_dump()


def n1(state, robot=None):
    rows = [o for group in state["obligations"].values() for o in group if o["norm"] == "N1"]
    return [o for o in rows if robot is None or o["bindings"].get("B") == robot]


def test_decide_at_100_apply_at_104_fulfilled_at_104():
    m = Match().decide(100, "b3").apply(104, "b3").monitor()
    (ob,) = n1(m.state(120))
    assert ob["status"] == "fulfilled" and ob["fulfilled_at"] == 104 and ob["holders"] == ["h2", "h3"]
    assert ob["created_at"] == 100 and ob["deadline"] == 110 and ob["trigger_seq"] == 1 and ob["closing_seq"] == 2


def test_still_active_at_the_deadline_violated_just_after_stamped_at_the_deadline_then_late():
    m = Match().decide(100, "b3").monitor()
    (at_110,) = n1(m.state(110.0))
    assert at_110["status"] == "active" and at_110["remaining"] == 0
    (at_110_1,) = n1(m.state(110.1))
    assert at_110_1["status"] == "violated" and at_110_1["violated_at"] == 110.0
    late = Match().decide(100, "b3").apply(115, "b3").monitor()
    (ob,) = n1(late.state(116))
    assert ob["status"] == "violated" and ob["violated_at"] == 110.0 and ob["late_fulfilment_at"] == 115
    (before,) = n1(late.state(112))
    assert before["late_fulfilment_at"] is None


def test_apply_at_exactly_the_deadline_fulfils():
    (ob,) = n1(Match().decide(100, "b3").apply(110, "b3").monitor().state(200))
    assert ob["status"] == "fulfilled" and ob["fulfilled_at"] == 110


def test_two_robots_two_instances():
    m = Match().decide(100, "b3").decide(102, "b5").apply(105, "b5").monitor()
    state = m.state(111)
    (three,), (five,) = n1(state, "b3"), n1(state, "b5")
    assert three["status"] == "violated" and three["violated_at"] == 110
    assert five["status"] == "fulfilled" and five["fulfilled_at"] == 105


def test_a_second_trigger_while_active_makes_no_second_instance():
    m = Match().decide(100, "b3").decide(103, "b3").monitor()
    assert len(n1(m.state(105))) == 1


def test_after_a_violation_a_new_trigger_arms_a_new_instance():
    m = Match().decide(100, "b3").decide(120, "b3").monitor()
    rows = sorted(n1(m.state(121)), key=lambda r: r["created_at"])
    assert [(r["created_at"], r["status"]) for r in rows] == [(100, "violated"), (120, "active")]


def test_an_aim_before_the_trigger_does_not_count():
    (ob,) = n1(Match().apply(95, "b3").decide(100, "b3").monitor().state(111))
    assert ob["status"] == "violated"


def test_forward_the_coach_message_before_the_kick_off(tmp_path):
    from webapp.society import SPEC_DIR
    from webapp.society.spec import load_path

    text = (SPEC_DIR / "thesis.yaml").read_text()
    text = text.replace(
        "  norms:\n    - id: N1\n",
        "  norms:\n    - id: forward-before-kickoff\n"
        '      norm: "IF DONE(coach, send-message(coach, GC-op, Msg)) THEN OBLIGED(GC-op, inform(GC-op, '
        'Players, Msg) BEFORE DONE(h-ref, inform(h-ref, society, gameSituation(KickOff))))"\n'
        "      source: test rule set\n    - id: N1\n",
        1,
    )
    (tmp_path / "thesis.yaml").write_text(text)
    society = load_path(tmp_path / "thesis.yaml")
    m = Match(society)
    m.add(1, "b6", "send-message", receiver="h4", message="press left")
    m.add(5, "h1", "inform", receiver="society", content="gameSituation(KickOff)")
    monitor = m.monitor()
    rows = [o for g in monitor.state(6)["obligations"].values() for o in g if o["norm"] == "forward-before-kickoff"]
    assert len(rows) == 1 and rows[0]["status"] == "violated" and rows[0]["violated_at"] == 5
    assert [
        o["status"]
        for g in monitor.state(4.9)["obligations"].values()
        for o in g
        if o["norm"] == "forward-before-kickoff"
    ] == ["active"]
    ok = Match(society).add(1, "b6", "send-message", receiver="h4", message="press left")
    ok.add(3, "h4", "inform", receiver="Players", content="'press left'").add(
        5, "h1", "inform", receiver="society", content="gameSituation(KickOff)"
    )
    rows = [
        o for g in ok.monitor().state(6)["obligations"].values() for o in g if o["norm"] == "forward-before-kickoff"
    ]
    assert rows[0]["status"] == "fulfilled" and rows[0]["fulfilled_at"] == 3


def _scene(state, scene_id):
    return [s for s in state["scenes"] if s["scene"] == scene_id]


def test_a_pushing_penalty_scene_played_in_order_is_complete():
    m = Match().add(61, "h1", "check", robot="b3", violation="Pushing").decide(62, "b3")
    m.add(63, "h1", "request", receiver="h2", content="apply-penalty(b3, standardRemovalPenalty)").apply(66, "b3")
    state = m.monitor().state(70)
    (decision,) = _scene(state, "penalty-decision")
    assert decision["status"] == "complete" and not decision["out_of_order"] and decision["completed_at"] == 63
    assert [mark["reached_at"] for mark in decision["landmarks"]] == [61, 62, 63]
    (applied,) = _scene(state, "apply-penalty")
    assert applied["status"] == "complete" and applied["follows"] == decision["id"]  # Figure 3.5: penalties


def test_apply_before_decide_is_flagged_out_of_order_and_incomplete():
    m = Match().apply(60, "b3").decide(62, "b3")
    state = m.monitor().state(70)
    (applied,) = _scene(state, "apply-penalty")
    assert applied["status"] == "in progress" and applied["out_of_order"]
    assert [mark["status"] for mark in applied["landmarks"]] == ["pending", "out of order"]
    (decision,) = _scene(state, "penalty-decision")
    assert decision["out_of_order"] and decision["status"] == "in progress"  # decided before any check


def test_or_branches_complete_by_either_path():
    accept = Match().add(120, "h5", "request", receiver="h1", content="pickup(b4)")
    accept.add(124, "h1", "decide-request", applicant="h5", request="pickup(b4)", decision="accept")
    accept.add(124.5, "h1", "inform", receiver="society", content="decide-request(h-tm, pickup(b4), 'accept')")
    accept.add(125, "h1", "request", receiver="h3", content="apply-request(h-tm, pickup(b4))")
    (scene,) = _scene(accept.monitor().state(130), "request-decision")
    assert scene["status"] == "complete"
    reject = Match().add(120, "h5", "request", receiver="h1", content="pickup(b4)")
    reject.add(124, "h1", "decide-request", applicant="h5", request="pickup(b4)", decision="reject")
    reject.add(124.5, "h1", "inform", receiver="society", content="decide-request(h-tm, pickup(b4), 'reject')")
    (scene,) = _scene(reject.monitor().state(130), "request-decision")
    assert scene["status"] == "complete" and [mark["status"] for mark in scene["landmarks"]][4:] == [
        "reached",
        "reached",
    ]


def test_the_state_at_a_past_time_and_a_replay_agree():
    m = Match().decide(100, "b3").apply(104, "b3").decide(130, "b5")
    full = m.monitor()
    partial = Match()
    partial.events = [e for e in m.events if e.t <= 105]
    assert full.state(105)["obligations"] == partial.monitor().state(105)["obligations"]
    # a live monitor, asked between its events (its answers kept until the next), ends where a replay ends
    live = Monitor(SOCIETY, OFFENSIVE, AGENTS)
    for e in m.events:
        live.state(e.t)
        live.apply(e)
        live.state(e.t + 50)
    assert live.state(200).model_dump() == fold(SOCIETY, OFFENSIVE, AGENTS, m.events).state(200).model_dump()


def test_a_prohibited_direct_message_from_the_coach_is_a_violation():
    m = Match().add(50, "b6", "communicate", receiver="b3", channel="direct").monitor()
    (v,) = m.state(51)["violations"]
    assert (
        v["kind"] == "prohibition"
        and v["norm"] == "coach.norms[2]"
        and v["violated_at"] == 50
        and v["holders"] == ["b6"]
    )


def test_a_request_decided_later_is_undecided_before_its_decision():
    m = Match().add(300, "h5", "request", receiver="h1", content="pickup(b4)")
    m.add(324, "h1", "decide-request", applicant="h5", request="pickup(b4)", decision="accept").monitor()
    monitor = m.monitor()
    (before,) = monitor.state(321)["requests"]
    assert before["decision"] is None and before["decided_at"] is None
    (after,) = monitor.state(324)["requests"]
    assert after["decision"] == "accept" and after["decided_at"] == 324


def test_limit_chooses_among_what_held_at_t():
    m = Match()
    m.apply(100, "b3")
    for i in range(5):
        m.apply(200 + 50 * i, "b2")
    (penalty,) = m.monitor().state(120, limit=1)["penalties"]
    assert penalty["robot"] == "b3" and penalty["active"]


def test_concurrent_removals_each_get_their_own_obligations():
    m = Match().apply(101, "b5").apply(111, "b2")
    m.add(136, "h4", "adjust-clock", state="timed-penalty-10sec-left", robot="b5")
    state = m.monitor().state(140)
    warnings = [o for g in state["obligations"].values() for o in g if o["norm"] == "srp-warning"]
    by_robot = {o["bindings"]["B"]: o for o in warnings}
    assert sorted(by_robot) == ["b2", "b5"]
    assert by_robot["b5"]["status"] == "fulfilled" and by_robot["b5"]["fulfilled_at"] == 136
    assert by_robot["b2"]["status"] == "active" and by_robot["b2"]["deadline"] == 146
    (owed,) = by_robot["b2"]["missing"]
    assert owed["act"] == "adjust-clock" and owed["args"] == {"state": "timed-penalty-10sec-left", "robot": "b2"}


def test_forwarding_a_failing_message_violates_the_drop_once_and_closes_it():
    m = Match().add(10, "b6", "send-message", receiver="h4", message="go 4")
    m.add(12, "h4", "check-coach-message", message="go 4", verdict=False)
    m.add(12, "h4", "inform", receiver="Players", content="'go 4'").add(12, "h4", "display", message="go 4")
    m.add(20, "h4", "drop", message="go 4", reason="too late")
    state = m.monitor().state(30)
    drops = [o for g in state["obligations"].values() for o in g if o["norm"] == "drop-failing-message"]
    assert [(o["status"], o["violated_at"], o["violated_by"]) for o in drops] == [("violated", 12, 3)]
    assert drops[0]["late_fulfilment_at"] is None  # the forward made the drop impossible: a later drop fulfils nothing
    assert [v["norm"] for v in state["violations"]].count("drop-failing-message") == 1
    assert not [o for o in state["obligations"]["active"] if o["norm"] == "drop-failing-message"]


def test_owed_acts_carry_the_bound_agents_not_placeholders():
    state = Match().decide(100, "b3").monitor().state(101)
    (ob,) = [o for o in state["obligations"]["active"] if o["norm"] == "N1"]
    (owed,) = ob["missing"]
    assert owed == {
        "act": "apply-penalty",
        "actor": "a-ref",
        "args": {"robot": "b3", "penalty": "standardRemovalPenalty"},
        "among": {},
        "text": "apply-penalty(b3, standardRemovalPenalty)",
        "words": "apply standardRemovalPenalty to b3",
    }
    assert ob["aims"] == ["DONE(a-ref, apply-penalty(b3, standardRemovalPenalty))"]


def test_the_game_rules_come_from_the_spec(tmp_path):
    """A rule set that writes a longer removal and a timed penalty of its own changes the monitor, no code."""
    from webapp.society import SPEC_DIR
    from webapp.society.spec import load_path

    text = (SPEC_DIR / "thesis.yaml").read_text()
    text = text.replace("  srpDuration: {value: 45,", "  srpDuration: {value: 60,", 1)
    text = text.replace("  Penalty: [standardRemovalPenalty,", "  Penalty: [standardRemovalPenalty, playerPushing,", 1)
    text = text.replace(
        "      standardRemovalPenalty: {duration: $srpDuration, warning: $srpWarningAt,",
        "      playerPushing: {duration: $srpWarningAt, source: test}\n"
        "      standardRemovalPenalty: {duration: $srpDuration, warning: $srpWarningAt,",
        1,
    )
    (tmp_path / "thesis.yaml").write_text(text)
    society = load_path(tmp_path / "thesis.yaml")
    m = Match(society).apply(100, "b3")
    m.add(100, "h2", "apply-penalty", robot="b4", penalty="playerPushing")
    state = m.monitor().state(150)
    assert state["robots"]["b3"]["state"] == "penalized" and state["robots"]["b3"]["remaining"] == 10
    assert state["robots"]["b4"]["state"] != "penalized"  # 35 s of its own, over at 135
    default = Match().apply(100, "b3").monitor().state(150)
    assert default["robots"]["b3"]["state"] != "penalized"  # 45 s in the thesis's rules


def test_a_console_shows_its_agents_newest_misses_and_what_is_owed_by_act():
    m = Match()
    for i, robot in enumerate(("b1", "b2", "b3", "b4", "b5", "b2")):
        m.decide(100 + 20 * i, robot)
    state = m.monitor().monitor.state(300)
    missed = state.missed_by("h2")
    assert [o.created_at for o in missed] == [200, 180, 160, 140, 120]  # the newest five, newest first
    assert state.missed_by("h4") == [] and len(state.missed_by("h2", shown=10)) == 6
    owed = m.decide(295, "b3").monitor().monitor.state(300).owed_acts("apply-penalty")
    assert [o.bindings["B"] for o in owed] == ["b3"] and owed[0].norm == "N1"
    assert m.monitor().monitor.state(300).owed_acts("adjust-clock") == []


def test_the_gc_op_owes_a_check_for_each_message_until_it_is_made():
    from webapp.coach.store import awaiting_check

    m = Match().add(10, "b6", "send-message", receiver="h4", message="go left")
    m.add(14, "b6", "send-message", receiver="h4", message="go right")
    waiting = awaiting_check(m.monitor().monitor.state(15))
    assert sorted(o.bindings["Msg"] for o in waiting) == ["go left", "go right"]
    assert {o.holders[0] for o in waiting} == {"h4"}
    m.add(16, "h4", "check-coach-message", message="go left", verdict=True)
    assert [o.bindings["Msg"] for o in awaiting_check(m.monitor().monitor.state(17))] == ["go right"]
