"""Scenes and their landmarks: each occurrence of a scene, which landmarks it reached when, and whether in the
scene's partial order (thesis 3.2.3, Figure 3.5).

An instance begins with an act its first landmark names (or an act of its own for a later landmark; the shared
illocutions inform and request, and walking, only ever begin a scene at its first landmark), is complete when
the pattern is, and is incomplete when the same scene begins again for the same parties first.
"""

from __future__ import annotations

import bisect
from collections import defaultdict
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, NamedTuple, cast

from pydantic import TypeAdapter

from webapp.monitor import state as out
from webapp.monitor.matching import ActPattern, EventPlan, Matcher, parsed
from webapp.monitor.rules import LandmarkRule, MonitorRules, SceneRule
from webapp.monitor.timeline import Log, Spans
from webapp.society import language as lang
from webapp.society import patterns as pat

SHARED_ACTS = {"inform", "request", "walk", "place"}


@dataclass(eq=False, slots=True)
class Entry:
    """A conjunct of a landmark an act may be an instance of, with what the fold needs to know of it."""

    scene: SceneRule
    li: int  # the landmark's place in the scene
    ci: int  # the conjunct's place in the landmark
    landmark: LandmarkRule
    pattern: ActPattern
    bit: int  # its landmark in a set of landmarks (a bit mask by place)
    after: int  # the landmarks it must come before: once one is reached, this is another occurrence
    requirement: Any  # the part of the scene's pattern that must hold when the landmark is reached
    begins: bool  # whether it may begin an instance
    # landmarks reached before its own -> (reached out of order, the scene complete with it): few of each
    outcomes: dict[int, tuple[bool, bool]] = field(default_factory=dict)


class Start(NamedTuple):
    """How an event begins an instance of a scene: the conjunct, the bindings and the agents they name."""

    entry: Entry
    bindings: dict[str, str]
    keys: frozenset[str]


@dataclass(eq=False, slots=True)
class SceneInstance:
    id: int
    scene: SceneRule
    started_at: float
    conjuncts: list[list[float | None] | None]  # when each conjunct was done, by landmark place; None: none yet
    reached_at: list[float | None]  # when each landmark was reached, by place
    current: dict[str, str]  # its bindings now: they grow as landmarks bind more
    keys: frozenset[str] = frozenset()  # the agents it is bound to now: which events may concern it
    reached: int = 0  # the landmarks reached so far, a bit mask by place (events come in time order)
    late: int = 0  # the landmarks reached out of the scene's order, a bit mask by place
    settled: out.Scene | None = None
    follows: int | None = None
    completed_at: float | None = None
    superseded_at: float | None = None
    grown: Log[dict[str, str]] | None = None  # the bindings with their times, once a landmark has bound more

    def bindings_at(self, t: float) -> dict[str, str]:
        return self.current if self.grown is None else (self.grown.at(t) or {})

    def model(self, t: float) -> out.Scene:
        found = self.answer(t)
        return found if isinstance(found, out.Scene) else self.keep(t, SCENES.validate_python([found])[0])

    def answer(self, t: float) -> out.Scene | dict:
        """Its answer at t: the kept model once nothing changes it, else the model's fields, to be validated with
        the other fresh answers of a question at once (one call into pydantic for many scenes)."""
        settled_at = self.completed_at if self.completed_at is not None else self.superseded_at
        if self.settled is not None and settled_at is not None and settled_at <= t:
            return self.settled  # complete or begun again: nothing changes it any more
        marks: list[out.Landmark | dict] = []
        out_of_order = False
        for li, lm in enumerate(self.scene.landmarks):
            at, done = self.reached_at[li], self.conjuncts[li]
            reached = at is not None and at <= t
            if not reached and (done is None or all(c is None or c > t for c in done)):
                marks.append(_pending(lm))  # nothing of it done by t: the same answer for every instance
                continue
            late = bool(self.late >> li & 1)
            out_of_order = out_of_order or (reached and late)
            marks.append(
                {
                    "id": lm.id,
                    "label": lm.label,
                    "status": ("out of order" if late else "reached") if reached else "pending",
                    "reached_at": at if reached else None,
                    "conjuncts": [
                        {"text": p.text, "done_at": c if c is not None and c <= t else None}
                        for p, c in zip(lm.patterns, done or [None] * len(lm.patterns), strict=True)
                    ],
                    "unobservable": list(lm.unobservable),
                }
            )
        complete = self.completed_at is not None and self.completed_at <= t
        superseded = self.superseded_at is not None and self.superseded_at <= t
        return {
            "id": self.id,
            "scene": self.scene.id,
            "bindings": self.bindings_at(t),
            "started_at": self.started_at,
            "status": "complete" if complete else "incomplete" if superseded else "in progress",
            "completed_at": self.completed_at if complete else None,
            "out_of_order": out_of_order,
            "follows": self.follows,
            "landmarks": marks,
        }

    def keep(self, t: float, answer: out.Scene) -> out.Scene:
        """The validated answer, kept when nothing can change it any more."""
        settled_at = self.completed_at if self.completed_at is not None else self.superseded_at
        if settled_at is not None and settled_at <= t:
            self.settled = answer
        return answer


SCENES = TypeAdapter(list[out.Scene])


_PENDING: dict[int, tuple[LandmarkRule, out.Landmark]] = {}


def _pending(lm: LandmarkRule) -> out.Landmark:
    known = _PENDING.get(id(lm))
    if known is None or known[0] is not lm:
        known = _PENDING[id(lm)] = (
            lm,
            out.Landmark(
                id=lm.id,
                label=lm.label,
                status="pending",
                reached_at=None,
                unobservable=list(lm.unobservable),
                conjuncts=[out.Conjunct(text=p.text, done_at=None) for p in lm.patterns],
            ),
        )
    return known[1]


class SceneBook:
    def __init__(self, rules: MonitorRules, matcher: Matcher, agents: Mapping[str, str]):
        self.matcher = matcher
        self.agents = agents
        self.instances: list[SceneInstance] = []
        self._index: dict[str, dict[str, list[Entry]]] = defaultdict(dict)
        self._agent_keys = frozenset(agents)
        self._assumed: dict[str, list[int]] = {}  # scene -> the places of landmarks taken as reached at its start
        for scene in rules.scenes:
            self._assumed[scene.id] = [
                li for li, lm in enumerate(scene.landmarks) if lm.always or lm.id in scene.assumed
            ]
            place = {lm.id: li for li, lm in enumerate(scene.landmarks)}
            for li, lm in enumerate(scene.landmarks):
                requirement = pat.requirement(scene.pattern, lm.id)
                after = sum(1 << place[r] for r, earlier in scene.before.items() if lm.id in earlier and r in place)
                first = lm.id in scene.entries
                for ci, p in enumerate(lm.patterns):
                    # an instance begins with the first act its first landmark names; shared illocutions carry
                    # many scenes, so only a first landmark begins one with them
                    begins = ci == 0 if first else p.act not in SHARED_ACTS
                    entry = Entry(scene, li, ci, lm, p, 1 << li, after, requirement, begins)
                    self._index[p.act].setdefault(scene.id, []).append(entry)
        self._open: dict[str, list[SceneInstance]] = defaultdict(list)
        self._latest: dict[str, SceneInstance] = {}
        self._started: list[float] = []
        self._completed: Log[SceneInstance] = Log()
        self._superseded: Log[SceneInstance] = Log()
        self._in_progress: Spans[SceneInstance] = Spans()

    def apply(self, event, roles: Mapping[str, str], plan: EventPlan) -> None:
        about, open_by_scene = plan.about, self._open
        for scene, entries, start in plan.scenes:
            open_now = open_by_scene.get(scene.id)
            if open_now:
                for inst in open_now:
                    keys = inst.keys
                    if keys and about and keys.isdisjoint(about):
                        continue  # about other agents than this instance is bound to: not its event
                    if self._progress(inst, entries, event, roles):
                        break  # the instance may leave the open ones: nothing more is read of them
                else:
                    if start is not None:
                        self._begin(scene, start, event)
            elif start is not None:
                self._begin(scene, start, event)

    def candidates(self, event, roles: Mapping[str, str]) -> tuple[tuple[SceneRule, list[Entry], Start | None], ...]:
        """The scenes and landmark conjuncts this event could be an instance of, whatever the bindings, and how it
        would begin one (a part of its plan): the first conjunct that may begin an instance and that it is an
        instance of, with the bindings, written with tokens for the event's opaque values."""
        forward, _ = self.matcher.tokens(event)
        found = []
        for entries in self._index.get(event.act, {}).values():
            scene = entries[0].scene
            fits = [e for e in entries if self.matcher.could_match(e.pattern, event, roles, scene.variables)]
            if not fits:
                continue
            start = None
            for e in fits:
                if not e.begins:
                    continue
                bindings = self.matcher.match(e.pattern, event, roles, {}, scene.variables, scene.domains)
                if bindings is not None:
                    start = Start(e, {k: forward.get(v, v) for k, v in bindings.items()}, self._keys(bindings))
                    break
            found.append((scene, fits, start))
        return tuple(found)

    def _progress(self, inst: SceneInstance, entries: list[Entry], event, roles) -> bool:
        scene, conjuncts, reached, match = inst.scene, inst.conjuncts, inst.reached, self.matcher.match
        for e in entries:
            if reached & e.bit:
                continue  # reached already: a repeat is another occurrence
            if reached & e.after:
                continue  # a step cannot come after one it precedes: this is another occurrence
            done = conjuncts[e.li]
            if done is not None and done[e.ci] is not None:
                continue  # done already
            current = inst.current
            bindings = match(e.pattern, event, roles, current, scene.variables, scene.domains)
            if bindings is None:
                continue
            if bindings != current:
                if inst.grown is None:
                    inst.grown = Log()
                    inst.grown.add(inst.started_at, current)
                inst.grown.add(event.t, bindings)
                inst.current = bindings
                inst.keys = self._keys(bindings)
            self._mark(inst, e, event)
            return True
        return False

    def _begin(self, scene: SceneRule, start: Start, event) -> None:
        _, back = self.matcher.tokens(event)
        e, bindings, keys = start
        if back:
            bindings = {k: back.get(v, v) for k, v in bindings.items()}
        n = len(scene.landmarks)
        inst = SceneInstance(len(self.instances) + 1, scene, event.t, [None] * n, [None] * n, bindings, keys)
        inst.follows = self._followed(scene, inst.keys)
        for li in self._assumed[scene.id]:
            inst.reached_at[li] = event.t
            inst.reached |= 1 << li
        still_open = []
        for old in self._open.get(scene.id, ()):
            if old.keys == inst.keys:
                old.superseded_at = event.t  # the same scene began again for the same parties
                self._superseded.add(event.t, old)
                self._in_progress.close(old.id, event.t)
            else:
                still_open.append(old)
        still_open.append(inst)
        self._open[scene.id] = still_open
        self.instances.append(inst)
        self._started.append(event.t)
        self._in_progress.open(inst.id, event.t, inst)
        self._latest[scene.id] = inst
        self._mark(inst, e, event)

    def _outcome(self, e: Entry, before: int) -> tuple[bool, bool]:
        """Reaching e's landmark after the landmarks `before`: whether out of order, whether the scene is complete."""
        scene = e.scene
        ids = {lm.id for li, lm in enumerate(scene.landmarks) if before >> li & 1}
        out_of_order = e.requirement is not None and not pat.complete(e.requirement, set(ids))
        return out_of_order, pat.complete(scene.pattern, ids | {e.landmark.id})

    def about(self, event) -> frozenset[str]:
        """The agents an event is about, in its arguments, not its actor (a part of its plan): never an opaque
        value."""
        found = set()
        for value in event.args.values():
            if isinstance(value, str):
                if value in self.agents:
                    found.add(value)
                elif "(" in value:
                    found |= {
                        n.text for n in lang.walk(parsed(value)) if isinstance(n, lang.Name) and n.text in self.agents
                    }
        return frozenset(found)

    def _keys(self, bindings: Mapping[str, str]) -> frozenset[str]:
        return self._agent_keys.intersection(bindings.values())

    def _followed(self, scene: SceneRule, mine: frozenset[str]) -> int | None:
        """The instance of a connected source scene this one follows (Figure 3.5): the latest with shared bindings."""
        for source in scene.follows:
            inst = self._latest.get(source)
            if inst is not None and inst.keys & mine:
                return inst.id
        return None

    def _mark(self, inst: SceneInstance, e: Entry, event) -> None:
        t = event.t
        done = inst.conjuncts[e.li]
        if done is None:
            done = inst.conjuncts[e.li] = [None] * len(e.landmark.patterns)
        done[e.ci] = t
        if None in done:
            return
        before = inst.reached
        outcome = e.outcomes.get(before)
        if outcome is None:
            outcome = e.outcomes[before] = self._outcome(e, before)
        inst.reached_at[e.li] = t
        if outcome[0]:
            inst.late |= e.bit
        inst.reached = before | e.bit
        if outcome[1] and inst.completed_at is None:
            inst.completed_at = t
            self._completed.add(t, inst)
            self._in_progress.close(inst.id, t)
            self._open[inst.scene.id].remove(inst)

    # ------------------------------------------------------------------------------------------ questions

    def at(self, t: float, limit: int) -> tuple[list[out.Scene], dict[str, int]]:
        """The scenes at t, at most `limit` of them: those in progress (the newest `limit`), then the newest that had
        ended by t, complete or incomplete, as many as the list has room for; and the whole counts."""
        in_progress = [
            i
            for i in self._in_progress.at(t)
            if i.started_at <= t
            and (i.completed_at is None or i.completed_at > t)
            and (i.superseded_at is None or i.superseded_at > t)
        ]
        picked = sorted(in_progress, key=lambda i: i.id)[-limit:]
        room = limit - len(picked)
        if room > 0:
            # by the time each ended, then by its number: complete and incomplete ones in one order
            ended = self._superseded.last_stamped(t, room) + self._completed.last_stamped(t, room)
            picked += [i for _, i in sorted(ended, key=lambda e: (e[0], e[1].id))[-room:]]
        n_complete, n_incomplete = self._completed.count(t), self._superseded.count(t)
        n_started = bisect.bisect_right(self._started, t)
        counts = {
            "scenes_in_progress": n_started - n_complete - n_incomplete,
            "scenes_incomplete": n_incomplete,
            "scenes_complete": n_complete,
        }
        picked = sorted(picked, key=lambda i: i.id)
        found = [i.answer(t) for i in picked]
        fresh = [k for k, a in enumerate(found) if isinstance(a, dict)]
        for k, model in zip(fresh, SCENES.validate_python([found[k] for k in fresh]), strict=True):
            found[k] = picked[k].keep(t, model)
        return cast(list[out.Scene], found), counts
