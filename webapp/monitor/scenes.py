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
from typing import cast

from pydantic import TypeAdapter

from webapp.monitor import state as out
from webapp.monitor.matching import Matcher, parsed
from webapp.monitor.rules import LandmarkRule, MonitorRules, SceneRule
from webapp.monitor.timeline import Log, Spans
from webapp.society import language as lang
from webapp.society import patterns as pat

SHARED_ACTS = {"inform", "request", "walk", "place"}


@dataclass
class LandmarkState:
    reached_at: float | None = None
    out_of_order: bool = False
    conjuncts: list[float | None] = field(default_factory=list)


@dataclass(eq=False)
class SceneInstance:
    id: int
    scene: SceneRule
    started_at: float
    landmarks: dict[str, LandmarkState]
    bindings: Log[dict[str, str]]  # the bindings grow as landmarks bind more: kept with their times
    keys: frozenset[str] = frozenset()  # the agents it is bound to now: which events may concern it
    reached_now: set[str] = field(default_factory=set)  # the landmarks reached so far (events come in time order)
    settled: out.Scene | None = None
    follows: int | None = None
    completed_at: float | None = None
    superseded_at: float | None = None

    def current(self) -> dict[str, str]:
        return self.bindings.values[-1]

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
        for lm in self.scene.landmarks:
            s = self.landmarks[lm.id]
            reached = s.reached_at is not None and s.reached_at <= t
            if not reached and all(c is None or c > t for c in s.conjuncts):
                marks.append(_pending(lm))  # nothing of it done by t: the same answer for every instance
                continue
            out_of_order = out_of_order or (reached and s.out_of_order)
            marks.append(
                {
                    "id": lm.id,
                    "label": lm.label,
                    "status": ("out of order" if s.out_of_order else "reached") if reached else "pending",
                    "reached_at": s.reached_at if reached else None,
                    "conjuncts": [
                        {"text": p.text, "done_at": c if c is not None and c <= t else None}
                        for p, c in zip(lm.patterns, s.conjuncts, strict=False)
                    ],
                    "unobservable": list(lm.unobservable),
                }
            )
        complete = self.completed_at is not None and self.completed_at <= t
        superseded = self.superseded_at is not None and self.superseded_at <= t
        return {
            "id": self.id,
            "scene": self.scene.id,
            "bindings": self.bindings.at(t) or {},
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
        self._index: dict[str, dict[str, list[tuple[SceneRule, int, int]]]] = defaultdict(dict)
        self._requirements: dict[tuple[str, str], object] = {}
        self._after: dict[tuple[str, str], frozenset[str]] = {}  # the landmarks a landmark must come before
        for scene in rules.scenes:
            for li, lm in enumerate(scene.landmarks):
                self._requirements[scene.id, lm.id] = pat.requirement(scene.pattern, lm.id)
                self._after[scene.id, lm.id] = frozenset(r for r, earlier in scene.before.items() if lm.id in earlier)
                for ci, p in enumerate(lm.patterns):
                    self._index[p.act].setdefault(scene.id, []).append((scene, li, ci))
        self._open: dict[str, list[SceneInstance]] = defaultdict(list)
        self._latest: dict[str, SceneInstance] = {}
        self._started: list[float] = []
        self._completed: Log[SceneInstance] = Log()
        self._superseded: Log[SceneInstance] = Log()
        self._in_progress = Spans[SceneInstance]()
        self._completes: dict[tuple, bool] = {}  # (pattern part, landmarks reached) -> complete: few of each

    def apply(self, event, roles: Mapping[str, str]) -> None:
        candidates = self._candidates(event, roles)
        if not candidates:
            return
        about = None
        for scene, entries in candidates:
            open_now = self._open.get(scene.id)
            if open_now and about is None:
                about = self._event_agents(event)
            if not open_now or not any(self._progress(inst, entries, event, roles, about) for inst in open_now):
                self._begin(scene, entries, event, roles)

    def _candidates(self, event, roles: Mapping[str, str]) -> list[tuple[SceneRule, list[tuple[SceneRule, int, int]]]]:
        """The scenes and landmark conjuncts this event could be an instance of, whatever the bindings: the
        same for every event of the same shape, so worked out once per shape."""
        by_scene = self._index.get(event.act)
        if not by_scene:
            return []

        def compute():
            found = []
            for entries in by_scene.values():
                scene = entries[0][0]
                fits = [
                    e
                    for e in entries
                    if self.matcher.could_match(scene.landmarks[e[1]].patterns[e[2]], event, roles, scene.variables)
                ]
                if fits:
                    found.append((scene, fits))
            return found

        return self.matcher.planned(event, roles, "scenes", compute)

    def _progress(self, inst: SceneInstance, entries, event, roles, about) -> bool:
        if inst.keys and about and not (inst.keys & about):
            return False  # about other agents than this instance is bound to: not its event
        scene = inst.scene
        for _, li, ci in entries:
            lm = scene.landmarks[li]
            state = inst.landmarks[lm.id]
            if state.reached_at is not None or state.conjuncts[ci] is not None:
                continue  # done already: a repeat is another occurrence
            if inst.reached_now and not self._after[scene.id, lm.id].isdisjoint(inst.reached_now):
                continue  # a step cannot come after one it precedes: this is another occurrence
            bindings = self.matcher.match(lm.patterns[ci], event, roles, inst.current(), scene.variables, scene.domains)
            if bindings is None:
                continue
            if bindings != inst.current():
                inst.bindings.add(event.t, bindings)
                inst.keys = self._keys(bindings)
            self._mark(inst, li, ci, event)
            return True
        return False

    def _begin(self, scene: SceneRule, entries, event, roles) -> None:
        for _, li, ci in entries:
            lm = scene.landmarks[li]
            if lm.id in scene.entries and ci > 0:
                continue  # an instance begins with the first act its first landmark names
            if lm.id not in scene.entries and lm.patterns[ci].act in SHARED_ACTS:
                continue  # shared illocutions carry many scenes: only a first landmark begins one with them
            bindings = self.matcher.match(lm.patterns[ci], event, roles, {}, scene.variables, scene.domains)
            if bindings is None:
                continue
            bound = Log[dict[str, str]]()
            bound.add(event.t, bindings)
            inst = SceneInstance(
                len(self.instances) + 1,
                scene,
                event.t,
                {m.id: LandmarkState(conjuncts=[None] * len(m.patterns)) for m in scene.landmarks},
                bound,
                self._keys(bindings),
            )
            inst.follows = self._followed(scene, inst.keys)
            for m in scene.landmarks:
                if m.always or m.id in scene.assumed:
                    inst.landmarks[m.id].reached_at = event.t
                    inst.reached_now.add(m.id)
            still_open = []
            for old in self._open.get(scene.id, []):
                if old.keys == inst.keys:
                    old.superseded_at = event.t  # the same scene began again for the same parties
                    self._superseded.add(event.t, old)
                    self._in_progress.close(old.id, event.t)
                else:
                    still_open.append(old)
            self._open[scene.id] = [*still_open, inst]
            self.instances.append(inst)
            self._started.append(event.t)
            self._in_progress.open(inst.id, event.t, inst)
            self._latest[scene.id] = inst
            self._mark(inst, li, ci, event)
            return

    def _complete(self, pattern, reached: frozenset[str]) -> bool:
        key = (id(pattern), reached)
        known = self._completes.get(key)
        if known is None:
            known = self._completes[key] = pat.complete(pattern, set(reached))
        return known

    def _event_agents(self, event) -> set[str]:
        """The agents an event is about (in its arguments, not its actor)."""
        found = set()
        for value in event.args.values():
            if isinstance(value, str):
                if value in self.agents:
                    found.add(value)
                elif "(" in value:
                    found |= {
                        n.text for n in lang.walk(parsed(value)) if isinstance(n, lang.Name) and n.text in self.agents
                    }
        return found

    def _keys(self, bindings: Mapping[str, str]) -> frozenset[str]:
        return frozenset(v for v in bindings.values() if v in self.agents)

    def _followed(self, scene: SceneRule, mine: frozenset[str]) -> int | None:
        """The instance of a connected source scene this one follows (Figure 3.5): the latest with shared bindings."""
        for source in scene.follows:
            inst = self._latest.get(source)
            if inst is not None and inst.keys & mine:
                return inst.id
        return None

    def _mark(self, inst: SceneInstance, li: int, ci: int, event) -> None:
        lm = inst.scene.landmarks[li]
        state = inst.landmarks[lm.id]
        state.conjuncts[ci] = event.t
        if all(c is not None for c in state.conjuncts):
            reached = frozenset(inst.reached_now)
            requirement = self._requirements[inst.scene.id, lm.id]
            state.reached_at = event.t
            state.out_of_order = requirement is not None and not self._complete(requirement, reached)
            inst.reached_now.add(lm.id)
            if inst.completed_at is None and self._complete(inst.scene.pattern, reached | {lm.id}):
                inst.completed_at = event.t
                self._completed.add(event.t, inst)
                self._in_progress.close(inst.id, event.t)
                self._open[inst.scene.id].remove(inst)

    # ------------------------------------------------------------------------------------------ questions

    def at(self, t: float, limit: int) -> tuple[list[out.Scene], dict[str, int]]:
        """The scenes at t: every one in progress, the newest `limit` complete and incomplete; whole counts."""
        in_progress = [
            i
            for i in self._in_progress.at(t)
            if i.started_at <= t
            and (i.completed_at is None or i.completed_at > t)
            and (i.superseded_at is None or i.superseded_at > t)
        ]
        picked = sorted(in_progress, key=lambda i: i.id)[-limit:]
        picked += self._superseded.last(t, limit) + self._completed.last(t, limit)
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
