"""The monitor's acceptance cases (N1: IF DONE(h-ref, decide-penalty(b, ...)) THEN OBLIGED(a-ref, apply-penalty(b, ...)
BEFORE 10 s)), and the semantics of HOUSE.md's "Monitor semantics"."""

from webapp.monitor.fold import EventView, Monitor, fold
from webapp.society.spec import load_society

SOCIETY = load_society()
OFFENSIVE = {"b1": "goalkeeper", "b2": "defender", "b3": "attacker", "b4": "attacker", "b5": "attacker", "b6": "coach",
             "h1": "h-ref", "h2": "a-ref", "h3": "a-ref", "h4": "GC-op", "h5": "h-tm"}
AGENTS = {k: ("human" if k.startswith("h") else "robot") for k in OFFENSIVE}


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

    def monitor(self) -> Monitor:
        return fold(self.society, OFFENSIVE, AGENTS, self.events)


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
    text = text.replace("  norms:\n    - id: N1\n", "  norms:\n    - id: forward-before-kickoff\n"
                        "      norm: \"IF DONE(coach, send-message(coach, GC-op, Msg)) THEN OBLIGED(GC-op, inform(GC-op, Players, Msg) BEFORE DONE(h-ref, inform(h-ref, society, gameSituation(KickOff))))\"\n"
                        "      source: test rule set\n    - id: N1\n", 1)
    (tmp_path / "thesis.yaml").write_text(text)
    society = load_path(tmp_path / "thesis.yaml")
    m = Match(society)
    m.add(1, "b6", "send-message", receiver="h4", message="press left")
    m.add(5, "h1", "inform", receiver="society", content="gameSituation(KickOff)")
    monitor = m.monitor()
    rows = [o for g in monitor.state(6)["obligations"].values() for o in g if o["norm"] == "forward-before-kickoff"]
    assert len(rows) == 1 and rows[0]["status"] == "violated" and rows[0]["violated_at"] == 5
    assert [o["status"] for g in monitor.state(4.9)["obligations"].values() for o in g if o["norm"] == "forward-before-kickoff"] == ["active"]
    ok = Match(society).add(1, "b6", "send-message", receiver="h4", message="press left")
    ok.add(3, "h4", "inform", receiver="Players", content="'press left'").add(5, "h1", "inform", receiver="society", content="gameSituation(KickOff)")
    rows = [o for g in ok.monitor().state(6)["obligations"].values() for o in g if o["norm"] == "forward-before-kickoff"]
    assert rows[0]["status"] == "fulfilled" and rows[0]["fulfilled_at"] == 3


def _scene(state, scene_id):
    return [s for s in state["scenes"] if s["scene"] == scene_id]


def test_a_pushing_penalty_scene_played_in_order_is_complete():
    m = Match().add(61, "h1", "check", robot="b3", violation="Pushing").decide(62, "b3")
    m.add(63, "h1", "request", receiver="h2", content="apply-penalty(b3, standardRemovalPenalty)").apply(66, "b3")
    state = m.monitor().state(70)
    (decision,) = _scene(state, "penalty-decision")
    assert decision["status"] == "complete" and not decision["out_of_order"] and decision["completed_at"] == 63
    assert [l["reached_at"] for l in decision["landmarks"]] == [61, 62, 63]
    (applied,) = _scene(state, "apply-penalty")
    assert applied["status"] == "complete" and applied["follows"] == decision["id"]  # Figure 3.5: penalties


def test_apply_before_decide_is_flagged_out_of_order_and_incomplete():
    m = Match().apply(60, "b3").decide(62, "b3")
    state = m.monitor().state(70)
    (applied,) = _scene(state, "apply-penalty")
    assert applied["status"] == "in progress" and applied["out_of_order"]
    assert [l["status"] for l in applied["landmarks"]] == ["pending", "out of order"]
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
    assert scene["status"] == "complete" and [l["status"] for l in scene["landmarks"]][4:] == ["reached", "reached"]


def test_the_state_at_a_past_time_and_a_replay_agree():
    m = Match().decide(100, "b3").apply(104, "b3").decide(130, "b5")
    full = m.monitor()
    partial = Match()
    partial.events = [e for e in m.events if e.t <= 105]
    assert full.state(105)["obligations"] == partial.monitor().state(105)["obligations"]
    assert fold(SOCIETY, OFFENSIVE, AGENTS, m.events).state(200) == fold(SOCIETY, OFFENSIVE, AGENTS, list(m.events)).state(200)


def test_a_prohibited_direct_message_from_the_coach_is_a_violation():
    m = Match().add(50, "b6", "communicate", receiver="b3", channel="direct").monitor()
    (v,) = m.state(51)["violations"]
    assert v["kind"] == "prohibition" and v["norm"] == "coach.norms[2]" and v["violated_at"] == 50 and v["holders"] == ["b6"]
