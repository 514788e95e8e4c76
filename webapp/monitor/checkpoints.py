"""A live match's monitor with a checkpoint behind it, so a correction or a back-dated event is cheap.

The monitor is a fold in match-time order: an event placed before the newest one (a late entry, a correction)
changes every state after it, and the fold cannot be wound back. So beside the live monitor a second one, the
checkpoint, follows `lag` seconds of match time behind it, and the events after the checkpoint are kept
(`pending`). An event that lands after the checkpoint (and a correction of an event after it) is folded by
handing the checkpoint the kept events in match-time order: the new live monitor costs the events of the last
`lag` seconds, not the match's. The checkpoint is used up by that; `rebuild` makes a new one (the live monitor's
owner runs it off the request path). An event before the checkpoint is a replay from the start, as without one.

Pure, like the fold: no store, no clock. State at t is the fold's of the events up to t whichever way it was
reached (tests/monitor/test_checkpoints.py holds it for any order of arrival).
"""

from __future__ import annotations

import bisect
from collections.abc import Callable, Iterable, Sequence

from webapp.monitor.fold import EventView, Monitor, replay_order

LAG = 120.0  # s of match time the checkpoint follows behind: the corrections and late entries of a match day


def _order(e: EventView) -> tuple[float, int]:
    return (e.t, e.seq)


class CheckpointedMonitor:
    """The live monitor of one match, fed the events as they arrive (`feed`); `live` answers the questions."""

    def __init__(self, make: Callable[[], Monitor], events: Sequence[EventView] = (), lag: float = LAG):
        self.make, self.lag = make, lag
        self.live = make()
        self.corrected: set[int] = set()  # every seq a known event corrects
        self.newest_t = 0.0
        self.checkpoint: Monitor | None = None
        self.checkpoint_t = 0.0  # the checkpoint has folded exactly the events up to this time
        self.pending: list[EventView] = []  # the events after checkpoint_t, in match-time order
        self.replays = 0  # from the start
        self.from_checkpoint = 0
        self.retired: list[Monitor] = []  # monitors replaced, for the owner to let go (`take_retired`)
        self._replay(list(events))

    # --- feeding --------------------------------------------------------------------------------------------

    def feed(self, new: Iterable[EventView]) -> str:
        """The new events (newer seqs than any fed); answers how they were folded: appended, from the checkpoint,
        or replayed from the start (`everything` afterwards holds every event fed)."""
        new = list(new)
        if not new:
            return "appended"
        in_order, previous = True, self.newest_t
        for e in new:
            if e.corrects_seq is not None or e.t < previous:
                in_order = False
                break
            previous = e.t
        self._all.extend(new)
        for e in new:
            if e.corrects_seq is not None:
                self.corrected.add(e.corrects_seq)
        if in_order:
            for e in new:
                self.live.apply(e)
            self.newest_t = max(self.newest_t, new[-1].t)
            self._keep(new)
            return "appended"
        if self.checkpoint is not None and self._after_checkpoint(new):
            self._keep(new)
            live, self.checkpoint = self.checkpoint, None  # used up: `rebuild` makes the next
            for e in self.pending:
                if e.seq not in self.corrected:
                    live.apply(e)
            # the old monitor is let go by the owner, off the request path: freeing a whole match's records costs
            # as much as the fold from the checkpoint
            self.retired.append(self.live)
            self.live = live
            self.newest_t = max(self.newest_t, max(e.t for e in new))
            self.from_checkpoint += 1
            return "from the checkpoint"
        self._replay(self._all)
        return "replayed"

    def take_retired(self) -> list[Monitor]:
        """The monitors replaced since the last call: the caller drops them where their freeing costs nobody."""
        retired, self.retired = self.retired, []
        return retired

    def _after_checkpoint(self, new: list[EventView]) -> bool:
        """Whether the checkpoint holds none of what the new events change: each lands after it, and each event
        they correct is one it has not folded."""
        kept = {e.seq for e in self.pending} | {e.seq for e in new}
        return all(e.t >= self.checkpoint_t for e in new) and all(
            e.corrects_seq is None or e.corrects_seq in kept for e in new
        )

    def _keep(self, new: list[EventView]) -> None:
        """The new events join the kept ones; the checkpoint folds those now `lag` behind the newest."""
        for e in new:
            if self.pending and _order(e) < _order(self.pending[-1]):
                bisect.insort(self.pending, e, key=_order)
            else:
                self.pending.append(e)
        if self.checkpoint is None:
            return
        horizon = self.newest_t - self.lag
        done = 0
        for e in self.pending:
            if e.t > horizon:
                break
            if e.seq not in self.corrected:
                self.checkpoint.apply(e)
            done += 1
        if done:
            self.checkpoint_t = max(self.checkpoint_t, self.pending[done - 1].t)
            del self.pending[:done]

    # --- from the start -------------------------------------------------------------------------------------

    def __len__(self) -> int:
        """How many events were fed."""
        return len(self._all)

    def everything(self) -> list[EventView]:
        """Every event fed so far, in the order fed."""
        return list(self._all)

    def _replay(self, events: list[EventView]) -> None:
        self._all = list(events)
        self.corrected = {e.corrects_seq for e in events if e.corrects_seq is not None}
        self.retired += [m for m in (self.checkpoint, getattr(self, "live", None)) if m is not None]
        self.live = self.make()
        for e in replay_order(events):
            self.live.apply(e)
        self.newest_t = max((e.t for e in events), default=0.0)
        self.checkpoint, self.checkpoint_t, self.pending = None, 0.0, sorted(events, key=_order)
        self.replays += 1

    def rebuild(self) -> None:
        """A new checkpoint `lag` behind the newest event, in one go (an owner whose feeds may run meanwhile
        takes the `snapshot` under its lock, folds it without, and `install`s it under its lock again)."""
        self.install(*self.fold_checkpoint(*self.snapshot()))

    def snapshot(self) -> tuple[list[EventView], float]:
        """What a new checkpoint folds: the events fed so far, up to `lag` behind the newest."""
        return list(self._all), self.newest_t - self.lag

    def fold_checkpoint(self, events: list[EventView], horizon: float) -> tuple[Monitor, float, int]:
        """The checkpoint of a snapshot (changes nothing here): the monitor, the time it folded up to, and how
        many of the events fed it saw."""
        checkpoint = self.make()
        ordered = replay_order(events)
        split = bisect.bisect_right([e.t for e in ordered], horizon)
        for e in ordered[:split]:
            checkpoint.apply(e)
        return checkpoint, ordered[split - 1].t if split else float("-inf"), len(events)

    def install(self, checkpoint: Monitor, t: float, fed: int) -> None:
        """A checkpoint that folded every event up to t of the first `fed` events fed; the events fed since
        are kept after it, or, when one of them lands before it, the checkpoint is dropped."""
        since = self._all[fed:]
        unfolded = [e for e in self._all[:fed] if e.t > t] + since
        kept = {e.seq for e in unfolded}
        if any(e.t < t or (e.corrects_seq is not None and e.corrects_seq not in kept) for e in since):
            return  # an event came meanwhile that the checkpoint would have had to fold
        self.checkpoint, self.checkpoint_t = checkpoint, t
        self.pending = sorted(unfolded, key=_order)
        self._keep([])
