"""A live monitor with a checkpoint answers as the fold does, however the events arrive: in order, late (placed
before the newest), or correcting one another, in batches, with the checkpoint rebuilt at any moment. State at t
is the fold's of the events up to t, and no path of `CheckpointedMonitor.feed` may change that."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from tests.synthetic import AGENTS, CONTRACTS, events
from webapp.monitor.checkpoints import CheckpointedMonitor
from webapp.monitor.fold import EventView, Monitor, fold
from webapp.society.spec import load_society

SOCIETY = load_society("thesis")
POOL = events(80)  # the synthetic match's first rounds: every scene type, t from 0 to about 260 s


def make() -> Monitor:
    return Monitor(SOCIETY, CONTRACTS, AGENTS)


@st.composite
def arrivals(draw):
    """The pool's events arriving in batches; some placed earlier than they were (late entries), some arriving
    as corrections of an earlier seq (same act, other time)."""
    out: list[EventView] = []
    for base in POOL:
        t = base.t
        if out and draw(st.integers(0, 9)) == 0:
            t = max(0.0, out[-1].t - draw(st.floats(0, 30)))  # entered late: earlier than the newest
        corrects = None
        if out and draw(st.integers(0, 14)) == 0:
            corrects = draw(st.sampled_from(out)).seq
        out.append(EventView(len(out) + 1, round(t, 2), base.actor, base.act, dict(base.args), corrects))
    cuts = sorted(draw(st.sets(st.integers(1, len(out) - 1), max_size=20)))
    batches = [out[a:b] for a, b in zip([0, *cuts], [*cuts, len(out)], strict=True)]
    rebuild_after = draw(st.sets(st.integers(0, len(batches) - 1), max_size=len(batches)))
    return batches, rebuild_after


@settings(max_examples=60, deadline=None)
@given(arrivals(), st.sampled_from([5.0, 30.0, 120.0]))
def test_any_arrival_gives_the_folds_state(plan, lag):
    batches, rebuild_after = plan
    live = CheckpointedMonitor(make, lag=lag)
    fed: list[EventView] = []
    for i, batch in enumerate(batches):
        live.feed(batch)
        fed += batch
        if i in rebuild_after:
            live.rebuild()
        reference = fold(SOCIETY, CONTRACTS, AGENTS, fed)
        for t in (fed[-1].t, max(e.t for e in fed), max(e.t for e in fed) / 2):
            assert live.live.state(t) == reference.state(t), (i, t)


def test_a_recent_correction_is_folded_from_the_checkpoint_and_an_old_one_from_the_start():
    stream = events(400)
    live = CheckpointedMonitor(make, stream[:300], lag=30.0)
    live.rebuild()
    assert live.checkpoint is not None and live.checkpoint_t <= stream[299].t - 30.0
    newest = stream[299]
    recent = EventView(401, newest.t, newest.actor, newest.act, dict(newest.args), corrects_seq=newest.seq)
    assert live.feed([recent]) == "from the checkpoint"
    assert live.live.state(newest.t) == fold(SOCIETY, CONTRACTS, AGENTS, [*stream[:300], recent]).state(newest.t)
    live.rebuild()
    old = stream[10]
    again = EventView(402, newest.t, old.actor, old.act, dict(old.args), corrects_seq=old.seq)
    assert live.feed([again]) == "replayed"
    assert live.replays == 2 and live.from_checkpoint == 1
