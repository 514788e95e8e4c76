"""The state at t depends on the events with time at most t and on nothing else: for random scripts over every
act of the vocabulary, the answer of a monitor that has seen the whole match (and been asked other times
first) equals that of a fresh monitor that has seen only the events up to t, field by field, at any limit."""

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tests.synthetic import AGENTS, CONTRACTS
from webapp.monitor.fold import EventView, Monitor
from webapp.society.spec import load_society
from webapp.society.vocabulary import allowed_values

SOCIETY = load_society()

ROBOTS = ["b2", "b3", "b5"]
MESSAGES = ["push up", "tip 1", "keep 2"]
FORMULAS = [
    "'ready'",
    "'set'",
    "'playing'",
    "'finished'",
    "'penalized'",
    "gameSituation(KickOff)",
    "gameSituation(GoalScored, home)",
    "decide-penalty(b3, Pushing, standardRemovalPenalty)",
    "apply-penalty(b3, standardRemovalPenalty)",
    "apply-penalty(b5, standardRemovalPenalty)",
    "pickup(b4)",
    "apply-request(h-tm, pickup(b4))",
    "decide-request(h-tm, pickup(b4), 'accept')",
    "clockState(timed-penalty-10sec-left, b3)",
    "'push up'",
    "'tip 1'",
]
# Steps that land on deadlines exactly (10 s to apply, 35 s and 45 s of a removal, 5 s fallen) as well as between them.
STEPS = [0.0, 0.0, 0.5, 1.0, 2.0, 5.0, 10.0, 35.0, 45.0]


def _value(type_name: str):
    if type_name == "robot":
        return st.sampled_from(ROBOTS)
    if type_name in ("agent",):
        return st.sampled_from(["h5", "b6", "h1"])
    if type_name == "formula":
        return st.sampled_from(FORMULAS)
    if type_name == "text":
        return st.sampled_from(MESSAGES)
    if type_name == "bool":
        return st.booleans()
    if type_name == "seconds":
        return st.sampled_from([5.0, 30.0, 45.0])
    if type_name == "receiver":
        return st.sampled_from(["h2", "h4", "h1", "b3", "Robots", "Players", "society"])
    values = allowed_values(SOCIETY, type_name)
    return st.sampled_from(values[:8]) if values else st.just("x")


ACTS = sorted(a for a in SOCIETY.acts if a not in ("switch-role", "swap-roles"))


@st.composite
def an_event(draw):
    act = draw(st.sampled_from([*ACTS, "switch-role"]))
    actor = draw(st.sampled_from(sorted(CONTRACTS)))
    if act == "switch-role":
        agent = draw(st.sampled_from(ROBOTS))
        return (
            actor,
            act,
            {
                "agent": agent,
                "from": CONTRACTS[agent],
                "to": draw(st.sampled_from(["attacker", "defender"])),
                "decided_by": "coach",
            },
        )
    spec = SOCIETY.acts[act]
    args = {}
    for arg in spec.args:
        if arg.optional and not draw(st.booleans()):
            continue
        args[arg.name] = draw(_value(arg.type))
    return actor, act, args


def _motifs(robot: str, message: str, verdict: bool, decision: str) -> list[list[tuple]]:
    """Coherent runs of acts (what a match is made of), each (delay, actor, act, args)."""
    srp = "standardRemovalPenalty"
    return [
        [
            (0, "h1", "decide-penalty", {"robot": robot, "violation": "Pushing", "penalty": srp}),
            (1, "h1", "request", {"receiver": "h2", "content": f"apply-penalty({robot}, {srp})"}),
            (5, "h2", "apply-penalty", {"robot": robot, "penalty": srp}),
        ],
        [
            (0, "h2", "apply-penalty", {"robot": robot, "penalty": srp}),
            (0, "h4", "adjust-clock", {"state": "timed-penalty-started", "robot": robot}),
            (35, "h4", "adjust-clock", {"state": "timed-penalty-10sec-left", "robot": robot}),
            (10, "h4", "adjust-clock", {"state": "timed-penalty-ended", "robot": robot}),
        ],
        [
            (0, "h5", "request", {"receiver": "h1", "content": f"pickup({robot})"}),
            (2, "h1", "decide-request", {"applicant": "h5", "request": f"pickup({robot})", "decision": decision}),
            (1, "h3", "apply-request", {"applicant": "h5", "request": f"pickup({robot})"}),
        ],
        [
            (0, "b6", "send-message", {"receiver": "h4", "message": message}),
            (2, "h4", "check-coach-message", {"message": message, "verdict": verdict}),
            (0, "h4", "inform", {"receiver": "Players", "content": f"'{message}'"}),
        ],
        [
            (0, "b6", "send-message", {"receiver": "h4", "message": message}),
            (2, "h4", "check-coach-message", {"message": message, "verdict": verdict}),
            (0, "h4", "drop", {"message": message, "reason": "noNumbers"}),
        ],
        [
            (0, "h4", "inform", {"receiver": "Robots", "content": "'ready'"}),
            (20, "h4", "inform", {"receiver": "Robots", "content": "'set'"}),
            (5, "h4", "inform", {"receiver": "Robots", "content": "'playing'"}),
            (3, "h1", "inform", {"receiver": "society", "content": "gameSituation(GoalScored, home)"}),
            (30, "h4", "inform", {"receiver": "Robots", "content": "'finished'"}),
        ],
        [(0, robot, "fall", {}), (6, robot, "get-up", {})],
        [(0, robot, "hold-ball", {}), (11, robot, "release-ball", {})],
    ]


@st.composite
def a_motif(draw):
    motifs = _motifs(
        draw(st.sampled_from(ROBOTS)),
        draw(st.sampled_from(MESSAGES)),
        draw(st.booleans()),
        draw(st.sampled_from(["accept", "reject"])),
    )
    steps = draw(st.sampled_from(motifs))
    keep = draw(st.lists(st.booleans(), min_size=len(steps), max_size=len(steps)))  # some acts never come
    return [
        (delay, actor, act, args) for (delay, actor, act, args), k in zip(steps, keep, strict=False) if k or delay == 0
    ]


@st.composite
def scripts(draw):
    """Motifs started at random times and interleaved, with random acts between them."""
    timed: list[tuple[float, int, str, str, dict]] = []
    n = 0
    for _ in range(draw(st.integers(1, 6))):
        start = draw(st.sampled_from([0.0, 1.0, 5.0, 10.0, 20.0, 35.0, 45.0, 60.0]))
        t = start
        for delay, actor, act, args in draw(a_motif()):
            t += delay
            n += 1
            timed.append((t, n, actor, act, args))
    t = 0.0
    for step, (actor, act, args) in draw(st.lists(st.tuples(st.sampled_from(STEPS), an_event()), max_size=15)):
        t += step
        n += 1
        timed.append((t, n, actor, act, args))
    timed.sort(key=lambda x: (x[0], x[1]))
    return [EventView(seq, t, actor, act, args) for seq, (t, _, actor, act, args) in enumerate(timed, 1)]


def _monitor(events) -> Monitor:
    m = Monitor(SOCIETY, CONTRACTS, AGENTS)
    for e in events:
        m.apply(e)
    return m


@settings(max_examples=250, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    events=scripts(),
    cut_at=st.floats(0, 1),
    shift=st.sampled_from([0.0, 0.0, 0.25, 1e-6, -1e-6]),
    asked=st.lists(st.floats(0, 400), max_size=3),
    limit=st.sampled_from([1, 2, 200]),
)
def test_the_state_at_t_is_that_of_the_events_up_to_t(events, cut_at, shift, asked, limit):
    times = [e.t for e in events]
    t = max(0.0, times[int(cut_at * (len(times) - 1))] + shift)
    whole = _monitor(events)
    for other in asked:  # earlier questions change nothing
        whole.state(other, limit=limit)
    prefix = _monitor([e for e in events if e.t <= t])
    assert whole.state(t, limit=limit).model_dump() == prefix.state(t, limit=limit).model_dump()


@settings(max_examples=100, deadline=None)
@given(events=scripts(), later=st.sampled_from([0.0, 4.0, 10.0, 10.5, 35.0, 50.0]))
def test_a_time_after_the_newest_event_is_that_of_a_monitor_fed_a_later_event(events, later):
    """Deadlines and timers run without events: asked at a later t, the monitor answers what it would answer had
    an event (an act no norm, scene or game rule names) arrived at t."""
    t = events[-1].t + later
    quiet = _monitor(events)
    nudged = _monitor([*events, EventView(len(events) + 1, t, "h5", "forfeit", {})])
    a, b = quiet.state(t).model_dump(), nudged.state(t).model_dump()
    for answer in (a, b):
        answer.pop("last_seq")
        answer["counts"] = dict(answer["counts"])
    assert a == b
