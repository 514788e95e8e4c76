"""The monitor: a pure fold of (spec, contracts, events) into scenes, obligations, clock, robots, penalties.

No I/O and no clock reads: time advances only with the events' `t` and with the time a question names, so a
match replays exactly. The fold keeps its state incrementally (an event touches only the rules, instances
and scenes indexed under its act) and every record keeps its times, so the state at any past t is read off
the records instead of replaying. Semantics (HOUSE.md, "Monitor semantics"):
- a deadline is inclusive: the aim at exactly the deadline fulfils;
- a second trigger while an instance is active creates no second instance;
- an aim done before the trigger does not count;
- a violation is stamped at its deadline, not when it was noticed;
- an aim done after the violation leaves it violated and records the late fulfilment.
"""

from __future__ import annotations

import bisect
from collections import defaultdict
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

from webapp.monitor.matching import ActPattern, Matcher, parsed
from webapp.monitor.rules import Compiled, Rule, SceneRule, compile_society, compiled_for
from webapp.society import language as lang
from webapp.society import patterns as pat
from webapp.society.spec import Society

TEAM_PHASES = ("ready", "set", "playing", "finished")
SHARED_ACTS = {"inform", "request", "walk", "place"}


@dataclass
class EventView:
    """What the monitor reads of an event."""

    seq: int
    t: float
    actor: str
    act: str
    args: dict
    corrects_seq: int | None = None


@dataclass
class Obligation:
    id: int
    rule: Rule
    bindings: dict
    holders: list[str]
    trigger_seq: int | None
    trigger: str
    created_at: float
    deadline_t: float | None
    done: list[tuple[int, float] | None]  # (seq, t) of the event that did each aim
    fulfilled_at: float | None = None
    closing_seq: int | None = None
    violated_at: float | None = None  # for event deadlines and prohibitions
    late_at: float | None = None
    late_seq: int | None = None
    inactive_at: float | None = None

    @property
    def violation_time(self) -> float | None:
        if self.violated_at is not None:
            return self.violated_at
        if self.deadline_t is not None and (self.fulfilled_at is None or self.fulfilled_at > self.deadline_t):
            return self.deadline_t
        return None

    def status(self, t: float) -> str:
        if self.created_at > t:
            return "future"
        if self.fulfilled_at is not None and self.fulfilled_at <= t:
            return "fulfilled"
        v = self.violation_time
        if v is not None and (t > v or (self.violated_at is not None and t >= v)):
            return "violated"
        if self.inactive_at is not None and self.inactive_at <= t:
            return "inactive"
        return "active"

    def as_dict(self, t: float) -> dict:
        status = self.status(t)
        out = {
            "id": self.id, "norm": self.rule.id, "kind": self.rule.kind, "text": self.rule.text, "source": self.rule.source,
            "bindings": self.bindings, "holders": self.holders, "trigger_seq": self.trigger_seq, "trigger": self.trigger,
            "created_at": self.created_at, "deadline": self.deadline_t, "deadline_text": self.rule.deadline_text,
            "status": status, "aims": [a.text for a in self.rule.aims],
            "missing": [a.text for a, d in zip(self.rule.aims, self.done) if d is None or d[1] > t],
            "closing_seq": self.closing_seq if status == "fulfilled" else None,
            "fulfilled_at": self.fulfilled_at if status == "fulfilled" else None,
            "violated_at": self.violation_time if status == "violated" else None,
            "late_fulfilment_at": self.late_at if (self.late_at is not None and self.late_at <= t) else None,
        }
        if status == "active" and self.deadline_t is not None:
            out["remaining"] = round(self.deadline_t - t, 3)
        return out


@dataclass
class LandmarkState:
    reached_at: float | None = None
    out_of_order: bool = False
    conjuncts: list[tuple[float, int] | None] = field(default_factory=list)


@dataclass
class SceneInstance:
    id: int
    scene: SceneRule
    bindings: dict
    started_at: float
    landmarks: dict[str, LandmarkState]
    follows: int | None = None
    completed_at: float | None = None
    superseded_at: float | None = None  # a new occurrence began before this one was complete
    seqs: list[int] = field(default_factory=list)
    keys: set = field(default_factory=set)  # the agents and values it is bound to: which events may concern it

    def reached(self, t: float) -> set[str]:
        return {lid for lid, s in self.landmarks.items() if s.reached_at is not None and s.reached_at <= t}

    def as_dict(self, t: float) -> dict:
        reached = self.reached(t)
        marks = []
        for lm in self.scene.landmarks:
            s = self.landmarks[lm.id]
            status = "pending"
            if lm.id in reached:
                status = "out of order" if s.out_of_order else "reached"
            marks.append({"id": lm.id, "label": lm.label, "status": status,
                          "reached_at": s.reached_at if lm.id in reached else None,
                          "conjuncts": [{"text": p.text, "done_at": (c[0] if c and c[0] <= t else None)} for p, c in zip(lm.patterns, s.conjuncts)],
                          "unobservable": list(lm.unobservable)})
        complete = self.completed_at is not None and self.completed_at <= t
        flagged = any(m["status"] == "out of order" for m in marks)
        status = "complete" if complete else ("incomplete" if self.superseded_at is not None and self.superseded_at <= t else "in progress")
        return {"id": self.id, "scene": self.scene.id, "bindings": self.bindings, "started_at": self.started_at,
                "status": status, "completed_at": self.completed_at if complete else None,
                "out_of_order": flagged, "follows": self.follows, "landmarks": marks}


@dataclass
class Penalty:
    robot: str
    penalty: str
    applied_at: float
    applied_seq: int
    ends_at: float | None
    ended_at: float | None = None
    warned_at: float | None = None
    started_by_clock: bool = False  # recorded by adjust-clock(timed-penalty-started) before any apply-penalty

    def active(self, t: float) -> bool:
        if self.applied_at > t:
            return False
        if self.ended_at is not None and self.ended_at <= t:
            return False
        return self.ends_at is None or t < self.ends_at


@dataclass
class TimerRecord:
    timer: Any
    robot: str
    started_at: float
    stopped_at: float | None = None
    obligation: int | None = None

    @property
    def fire_at(self) -> float:
        return self.started_at + self.timer.after


class Monitor:
    """Feed events with `apply`, in the order of their seq; ask `state(t)`."""

    def __init__(self, society: Society, contracts: Mapping[str, str], agents: Mapping[str, str], compiled: Compiled | None = None):
        self.society = society
        self.compiled = compiled or _compiled(society)
        self.matcher = Matcher(society)
        self.initial = dict(contracts)
        self.roles = dict(contracts)
        self.agents = dict(agents)
        self.role_log: list[tuple[float, dict]] = [(0.0, dict(contracts))]
        self.now = 0.0
        self.last_seq = 0
        # The state at a time, for the events applied so far, is one answer: kept until the next event (callers
        # read it and never change it), so many viewers of one match cost one computation.
        self._answers: dict[tuple[float, int], dict] = {}
        self.obligations: list[Obligation] = []
        self.scenes: list[SceneInstance] = []
        self.penalties: list[Penalty] = []
        self.timers: list[TimerRecord] = []
        self.phase_log: list[tuple[float, str]] = [(0.0, "initial")]
        self.half_log: list[tuple[float, int]] = [(0.0, 1)]
        self.score_log: list[tuple[float, str]] = []
        self.stoppages: list[tuple[float, str, str]] = []
        self.requests: list[dict] = []
        self.decisions: list[dict] = []
        self.last_player_act: list[float] = []
        self.messages: dict[str, dict] = {}
        self.out_of_order_input = False
        # indexes: act -> what an event of that act may touch
        self._triggers: dict[str, list[Rule]] = defaultdict(list)
        self._prohibitions: dict[str, list[Rule]] = defaultdict(list)
        self._deadline_acts: dict[str, list[Rule]] = defaultdict(list)
        for rule in self.compiled.rules:
            if rule.kind == "obligation" and rule.trigger is not None:
                self._triggers[rule.trigger.act].append(rule)
                if rule.deadline_event is not None:
                    self._deadline_acts[rule.deadline_event.act].append(rule)
            elif rule.kind == "prohibition":
                for aim in rule.aims:
                    self._prohibitions[aim.act].append(rule)
        self._waiting: dict[str, list[Obligation]] = defaultdict(list)  # act -> active obligations with that aim undone
        self._by_deadline_act: dict[str, list[Obligation]] = defaultdict(list)
        self._active_keys: dict[tuple, Obligation] = {}
        self._landmark_index: dict[str, dict[str, list[tuple[SceneRule, int, int]]]] = defaultdict(dict)
        self._requirements: dict[tuple[str, str], object] = {}
        for scene in self.compiled.scenes:
            for li, lm in enumerate(scene.landmarks):
                self._requirements[scene.id, lm.id] = pat.requirement(scene.pattern, lm.id)
                for ci, p in enumerate(lm.patterns):
                    self._landmark_index[p.act].setdefault(scene.id, []).append((scene, li, ci))
        self._open_scenes: dict[str, list[SceneInstance]] = defaultdict(list)
        self._latest: dict[str, SceneInstance] = {}
        self._timer_starts = defaultdict(list)
        self._timer_stops = defaultdict(list)
        for timer in society.timers:
            self._timer_starts[timer.start].append(timer)
            self._timer_stops[timer.stop].append(timer)
        self._pending_timers: list[TimerRecord] = []
        self._running: dict[tuple[str, str], TimerRecord] = {}
        # Sorted times, so that a question about any t counts and finds records without a scan.
        self._ob_created: list[float] = []
        self._fulfilled_times: list[float] = []
        self._violation_times: list[float] = []  # prohibitions and event deadlines
        self._deadlines: list[tuple[float, int]] = []  # time bounds not met on time (removed when met)
        self._open_ended: dict[int, Obligation] = {}  # no time bound, not yet fulfilled
        self._ob_span = 0.0
        self._scene_started: list[float] = []
        self._completed_times: list[float] = []
        self._superseded_times: list[float] = []
        self._unfinished: dict[int, SceneInstance] = {}
        self._scene_span = 0.0

    # ------------------------------------------------------------------------------------------ folding

    def apply(self, event: EventView) -> None:
        self._answers.clear()
        if event.t < self.now:
            self.out_of_order_input = True  # the records stay valid in arrival order; a replay sorts by time
        self._advance(event.t)
        self.now = max(self.now, event.t)
        self.last_seq = event.seq
        if event.act in ("switch-role", "swap-roles"):
            self._switch(event)
        self._fulfil(event)
        self._event_deadlines(event)
        self._trigger(event)
        self._prohibit(event)
        self._scenes(event)
        self._game(event)
        self._timer_events(event)

    def _advance(self, t: float) -> None:
        """Fire the timers due by t (a robot still down, the ball still held)."""
        if not self._pending_timers:
            return
        still = []
        for rec in self._pending_timers:
            if rec.stopped_at is None and rec.fire_at <= t:
                self._fire(rec)
            elif rec.stopped_at is None:
                still.append(rec)
        self._pending_timers = still

    def _switch(self, event: EventView) -> None:
        if event.act == "switch-role":
            self.roles[event.args["agent"]] = event.args["to"]
        else:
            a, b = event.args["agents"]
            ra, rb = event.args["roles"]
            self.roles[a], self.roles[b] = rb, ra
        self.role_log.append((event.t, dict(self.roles)))

    def _fulfil(self, event: EventView) -> None:
        waiting = self._waiting.get(event.act)
        if not waiting:
            return
        keep = []
        for ob in waiting:
            if ob.fulfilled_at is not None or ob.late_at is not None or ob.trigger_seq == event.seq:
                continue
            done_now = False
            for i, aim in enumerate(ob.rule.aims):
                if ob.done[i] is not None or aim.act != event.act:
                    continue
                if ob.holders and event.actor not in ob.holders:
                    continue
                if self.matcher.match(aim, event, self.roles, ob.bindings, ob.rule.variables, ob.rule.domains) is not None:
                    ob.done[i] = (event.seq, event.t)
                    done_now = True
            if done_now and all(d is not None for d in ob.done):
                late = (ob.violated_at is not None and event.t >= ob.violated_at) or (ob.deadline_t is not None and event.t > ob.deadline_t)
                if late:
                    ob.late_at, ob.late_seq = event.t, event.seq
                else:
                    ob.fulfilled_at, ob.closing_seq = event.t, event.seq
                    bisect.insort(self._fulfilled_times, event.t)
                    if ob.deadline_t is not None:
                        self._deadlines.remove((ob.deadline_t, ob.id))
                    self._ob_span = max(self._ob_span, event.t - ob.created_at)
                self._open_ended.pop(ob.id, None)
                self._active_keys.pop(self._key(ob.rule, ob.bindings), None)
                continue
            keep.append(ob)
        self._waiting[event.act] = keep

    def _event_deadlines(self, event: EventView) -> None:
        for ob in self._by_deadline_act.get(event.act, []):
            if ob.fulfilled_at is None and ob.violated_at is None and ob.trigger_seq != event.seq:
                if self.matcher.match(ob.rule.deadline_event, event, self.roles, ob.bindings, ob.rule.variables) is not None:
                    ob.violated_at = event.t
                    bisect.insort(self._violation_times, event.t)
                    self._open_ended.pop(ob.id, None)
                    self._ob_span = max(self._ob_span, event.t - ob.created_at)

    def _key(self, rule: Rule, bindings: Mapping) -> tuple:
        return (rule.id, tuple(sorted((k, v) for k, v in bindings.items() if k in rule.aim_variables)))

    def _trigger(self, event: EventView) -> None:
        for rule in self._triggers.get(event.act, []):
            bindings = self.matcher.match(rule.trigger, event, self.roles, {}, rule.variables, rule.domains)
            if bindings is None:
                continue
            key = self._key(rule, bindings)
            current = self._active_keys.get(key)
            if current is not None and current.status(event.t) == "active":
                continue  # a second trigger while an instance is active creates none
            deadline = event.t + rule.deadline_seconds if rule.deadline_seconds is not None else None
            holders = self.matcher.holders(rule.holder, self.roles, bindings, rule.variables)
            ob = Obligation(len(self.obligations) + 1, rule, bindings, holders, event.seq, rule.trigger.text, event.t,
                            deadline, [None] * len(rule.aims))
            self._register(ob, key)

    def _record(self, ob: Obligation) -> None:
        self.obligations.append(ob)
        self._ob_created.append(ob.created_at)
        if ob.violated_at is not None:
            bisect.insort(self._violation_times, ob.violated_at)
        elif ob.deadline_t is not None:
            bisect.insort(self._deadlines, (ob.deadline_t, ob.id))
            self._ob_span = max(self._ob_span, ob.deadline_t - ob.created_at)
        else:
            self._open_ended[ob.id] = ob

    def _register(self, ob: Obligation, key: tuple) -> None:
        self._record(ob)
        self._active_keys[key] = ob
        for aim in {a.act for a in ob.rule.aims}:
            self._waiting[aim].append(ob)
        if ob.rule.deadline_event is not None:
            self._by_deadline_act[ob.rule.deadline_event.act].append(ob)

    def _prohibit(self, event: EventView) -> None:
        for rule in self._prohibitions.get(event.act, []):
            for aim in rule.aims:
                if aim.act != event.act:
                    continue
                bindings = self.matcher.match(aim, event, self.roles, {}, rule.variables, rule.domains)
                if bindings is None:
                    continue
                holders = self.matcher.holders(rule.holder, self.roles, bindings, rule.variables)
                if holders and event.actor not in holders:
                    continue
                ob = Obligation(len(self.obligations) + 1, rule, bindings, [event.actor], event.seq, aim.text, event.t, None,
                                [(event.seq, event.t)], violated_at=event.t, closing_seq=event.seq)
                self._record(ob)

    def _event_agents(self, event: EventView) -> set:
        """The agents an event is about (in its arguments, not its actor)."""
        found = set()
        for value in event.args.values():
            if isinstance(value, str):
                if value in self.agents:
                    found.add(value)
                elif "(" in value:
                    found |= {n.text for n in lang.walk(parsed(value)) if isinstance(n, lang.Name) and n.text in self.agents}
        return found

    def _scenes(self, event: EventView) -> None:
        by_scene = self._landmark_index.get(event.act)
        if not by_scene:
            return
        values = None
        for scene_id, entries in by_scene.items():
            scene = entries[0][0]
            progressed = False
            open_now = self._open_scenes.get(scene_id, [])
            if open_now and values is None:
                values = self._event_agents(event)
            for inst in open_now:
                if inst.keys and values and not (inst.keys & values):
                    continue  # about other agents than this instance is bound to: not its event
                for _, li, ci in entries:
                    lm = scene.landmarks[li]
                    state = inst.landmarks[lm.id]
                    if state.reached_at is not None or state.conjuncts[ci] is not None:
                        continue  # done already: a repeat is another occurrence
                    if any(lm.id in scene.before.get(r, ()) for r in inst.reached(event.t)):
                        continue  # a step cannot come after one it precedes: this is another occurrence
                    bindings = self.matcher.match(lm.patterns[ci], event, self.roles, inst.bindings, scene.variables, scene.domains)
                    if bindings is None:
                        continue
                    inst.bindings = bindings
                    inst.keys = self._keys(bindings)
                    self._mark(inst, li, ci, event)
                    progressed = True
                    break
                if progressed:
                    break
            if progressed:
                continue
            for _, li, ci in entries:
                lm = scene.landmarks[li]
                if lm.id in scene.entries and ci > 0:
                    continue  # an instance begins with the first act its first landmark names
                if lm.id not in scene.entries and lm.patterns[ci].act in SHARED_ACTS:
                    # inform and request are the society's shared illocutions (3.2.2) and walking is observed all
                    # the time: they carry many scenes, so only a scene's first landmark, or an act of its own,
                    # begins an instance.
                    continue
                bindings = self.matcher.match(lm.patterns[ci], event, self.roles, {}, scene.variables, scene.domains)
                if bindings is None:
                    continue
                inst = SceneInstance(len(self.scenes) + 1, scene, bindings, event.t,
                                     {l.id: LandmarkState(conjuncts=[None] * len(l.patterns)) for l in scene.landmarks})
                inst.keys = self._keys(bindings)
                inst.follows = self._followed(scene, bindings)
                for l in scene.landmarks:
                    if l.always or l.id in scene.assumed:
                        inst.landmarks[l.id].reached_at = event.t
                still_open = []
                for old in self._open_scenes.get(scene.id, []):
                    if old.keys == inst.keys:
                        old.superseded_at = event.t  # the same scene began again for the same parties
                        bisect.insort(self._superseded_times, event.t)
                        self._unfinished.pop(old.id, None)
                        self._scene_span = max(self._scene_span, event.t - old.started_at)
                    else:
                        still_open.append(old)
                self._open_scenes[scene.id] = still_open + [inst]
                self.scenes.append(inst)
                self._scene_started.append(inst.started_at)
                self._unfinished[inst.id] = inst
                self._latest[scene.id] = inst
                self._mark(inst, li, ci, event)
                break

    def _keys(self, bindings: Mapping) -> set:
        return {v for v in bindings.values() if v in self.agents}

    def _followed(self, scene: SceneRule, bindings: Mapping) -> int | None:
        """The instance of a connected source scene this one follows (Figure 3.5): the latest with shared bindings."""
        mine = self._keys(bindings)
        for source in scene.follows:
            inst = self._latest.get(source)
            if inst is not None and inst.keys & mine:
                return inst.id
        return None

    def _mark(self, inst: SceneInstance, li: int, ci: int, event: EventView) -> None:
        lm = inst.scene.landmarks[li]
        state = inst.landmarks[lm.id]
        state.conjuncts[ci] = (event.t, event.seq)
        inst.seqs.append(event.seq)
        if all(c is not None for c in state.conjuncts):
            reached = inst.reached(event.t)
            requirement = self._requirements[inst.scene.id, lm.id]
            state.reached_at = event.t
            state.out_of_order = requirement is not None and not pat.complete(requirement, reached)
            if inst.completed_at is None and pat.complete(inst.scene.pattern, reached | {lm.id}):
                inst.completed_at = event.t
                bisect.insort(self._completed_times, event.t)
                self._scene_span = max(self._scene_span, event.t - inst.started_at)
                self._unfinished.pop(inst.id, None)
                self._open_scenes[inst.scene.id].remove(inst)

    # ------------------------------------------------------------------------------------------ game state

    def _content(self, event: EventView):
        value = event.args.get("content")
        return parsed(value) if isinstance(value, str) else None

    def _game(self, event: EventView) -> None:
        act, args = event.act, event.args
        if self.agents.get(event.actor) == "robot":
            self.last_player_act.append(event.t)
        if act == "inform":
            content = self._content(event)
            receiver = args.get("receiver")
            if isinstance(content, (lang.Str, lang.Name)) and content.text in TEAM_PHASES and receiver in ("Robots", "Players"):
                if content.text == "ready" and self.phase_log[-1][1] == "finished":
                    self.half_log.append((event.t, self.half_log[-1][1] + 1))
                self.phase_log.append((event.t, content.text))
            elif isinstance(content, lang.Atom) and content.pred == "gameSituation" and content.args:
                situation = getattr(content.args[0], "text", "")
                if situation == "GoalScored" and len(content.args) > 1:
                    self.score_log.append((event.t, getattr(content.args[1], "text", "")))
        elif act == "decide-penalty":
            self.decisions.append({"seq": event.seq, "t": event.t, "robot": args.get("robot"), "violation": args.get("violation"),
                                   "penalty": args.get("penalty"), "by": event.actor})
        elif act == "apply-penalty":
            ends = event.t + self.society.parameters["srpDuration"].seconds if args.get("penalty") == "standardRemovalPenalty" else None
            started = self._active_penalty(args["robot"], event.t)
            if started is not None and started.started_by_clock:
                started.penalty = args.get("penalty", started.penalty)  # the GC-op's clock came first: one penalty
            else:
                self.penalties.append(Penalty(args["robot"], args.get("penalty", ""), event.t, event.seq, ends))
        elif act == "adjust-clock":
            robot = args.get("robot")
            state = args.get("state")
            if state == "timed-penalty-started" and robot and self._active_penalty(robot, event.t) is None:
                # Table C.8 λ2: the GC-op starts the penalty's clock (the GameController shows it with its time)
                remaining = args.get("remaining")
                ends = event.t + (remaining if remaining is not None else self.society.parameters["srpDuration"].seconds)
                if remaining is None and args.get("penalty") not in (None, "standardRemovalPenalty"):
                    ends = None
                self.penalties.append(Penalty(robot, args.get("penalty", ""), event.t, event.seq, ends, started_by_clock=True))
            for p in reversed(self.penalties):
                if p.robot == robot and p.active(event.t):
                    if state == "timed-penalty-ended":
                        p.ended_at = event.t
                    elif state == "timed-penalty-10sec-left":
                        p.warned_at = event.t
                    break
            if state == "half-game":
                self.half_log.append((event.t, self.half_log[-1][1] + 1))
        elif act == "request":
            content = self._content(event)
            if content is not None:
                self.requests.append({"seq": event.seq, "t": event.t, "by": event.actor, "request": lang.semiformal(content),
                                      "decision": None, "decided_at": None, "applied_at": None})
        elif act in ("decide-request", "apply-request"):
            text = lang.semiformal(parsed(args.get("request", ""))) if isinstance(args.get("request"), str) else ""
            for r in reversed(self.requests):
                if r["request"] == text and r["by"] == args.get("applicant"):
                    if act == "decide-request" and r["decision"] is None:
                        r["decision"], r["decided_at"] = args.get("decision"), event.t
                        break
                    if act == "apply-request" and r["applied_at"] is None:
                        r["applied_at"] = event.t
                        break
        elif act == "decide-stoppage":
            self.stoppages.append((event.t, args.get("stoppage", ""), args.get("phase", "")))
        elif act == "send-message":
            self.messages[str(args.get("message"))] = {"sent_at": event.t, "seq": event.seq, "by": event.actor, "fate": "pending"}
        elif act in ("inform", "display", "drop"):
            pass

    def _active_penalty(self, robot: str, t: float) -> Penalty | None:
        return next((p for p in reversed(self.penalties) if p.robot == robot and p.active(t)), None)

    def _timer_events(self, event: EventView) -> None:
        if event.act in self._timer_stops:
            for timer in self._timer_stops[event.act]:
                rec = self._running.pop((timer.id, event.actor), None)
                if rec is not None:
                    rec.stopped_at = event.t
        for timer in self._timer_starts.get(event.act, ()):
            rec = TimerRecord(timer, event.actor, event.t)
            self.timers.append(rec)
            self._pending_timers.append(rec)
            self._running[timer.id, event.actor] = rec

    def _fire(self, rec: TimerRecord) -> None:
        ob = self._timer_obligation(rec, len(self.obligations) + 1)
        rec.obligation = ob.id
        self._register(ob, (ob.rule.id, rec.robot, rec.started_at))

    def _timer_obligation(self, rec: TimerRecord, oid: int) -> Obligation:
        """A timer ran out: the head referee is obliged to decide the penalty the norm library names."""
        timer = rec.timer
        text = f"IF NOT DONE({rec.robot}, {timer.stop}) BEFORE ${timer.after_param} THEN OBLIGED(h-ref, decide-penalty({rec.robot}, {timer.violation}, {timer.penalty}))"
        aim = ActPattern(lang.Name("h-ref"), "decide-penalty", (lang.Name(rec.robot), lang.Name(timer.violation), None), (),
                         f"DONE(h-ref, decide-penalty({rec.robot}, {timer.violation}, {timer.penalty}))")
        rule = Rule(f"timer:{timer.id}", "obligation", text, timer.source, lang.Name("h-ref"), None, (aim,), None, None, "",
                    frozenset(), ())
        holders = self.matcher.holders(lang.Name("h-ref"), self.roles, {}, frozenset())
        return Obligation(oid, rule, {"robot": rec.robot}, holders, None,
                          f"{rec.robot}: {timer.start} at {rec.started_at}, no {timer.stop} by {rec.fire_at}", rec.fire_at, None, [None])

    # ------------------------------------------------------------------------------------------ questions

    def roles_at(self, t: float) -> dict[str, str]:
        i = bisect.bisect_right([x[0] for x in self.role_log], t) - 1
        return dict(self.role_log[max(i, 0)][1])

    def phase_at(self, t: float) -> str:
        i = bisect.bisect_right([x[0] for x in self.phase_log], t) - 1
        return self.phase_log[max(i, 0)][1]

    def clock(self, t: float) -> dict:
        half_i = bisect.bisect_right([x[0] for x in self.half_log], t) - 1
        half_start, half = self.half_log[max(half_i, 0)]
        played = 0.0
        for (t0, phase), nxt in zip(self.phase_log, self.phase_log[1:] + [(float("inf"), "")]):
            if phase != "playing" or t0 < half_start:
                continue
            played += max(0.0, min(nxt[0], t) - t0) if t0 <= t else 0.0
        duration = self.society.parameters["halfDuration"].seconds
        return {"half": half, "phase": self.phase_at(t), "played": round(played, 3), "remaining": round(max(0.0, duration - played), 3)}

    def robot_states(self, t: float) -> dict[str, dict]:
        roles = self.roles_at(t)
        phase = self.phase_at(t)
        out = {}
        for key, kind in sorted(self.agents.items()):
            if kind != "robot":
                continue
            penalty = next((p for p in reversed(self.penalties) if p.robot == key and p.active(t)), None)
            state = "penalized" if penalty else (phase if phase in TEAM_PHASES else "initial")
            entry = {"role": roles.get(key), "state": state}
            if penalty:
                entry["penalty"] = penalty.penalty
                if penalty.ends_at is not None:
                    entry["remaining"] = round(penalty.ends_at - t, 3)
            down = next((r for r in self.timers if r.robot == key and r.timer.start == "fall" and r.started_at <= t
                         and (r.stopped_at is None or r.stopped_at > t)), None)
            if down:
                entry["fallen_for"] = round(t - down.started_at, 3)
            out[key] = entry
        return out

    def alerts(self, t: float) -> list[dict]:
        out = []
        for rec in self.timers:
            if rec.started_at <= t and (rec.stopped_at is None or rec.stopped_at > t) and t >= rec.fire_at:
                out.append({"kind": rec.timer.id, "robot": rec.robot, "since": rec.started_at,
                            "message": f"{rec.robot}: {rec.timer.start} for {t - rec.started_at:.1f} s (> {rec.timer.after:g} s): "
                                       f"{rec.timer.violation}, {rec.timer.penalty} ({rec.timer.source})"})
        for p in self.penalties:
            if p.ends_at is not None and p.active(t) and p.warned_at is None and t >= p.applied_at + self.society.parameters["srpWarningAt"].seconds:
                out.append({"kind": "srp-warning", "robot": p.robot, "since": p.applied_at,
                            "message": f"{p.robot}: 10 s left of the removal penalty; the GC-op announces it (Table C.8)"})
        if self.phase_at(t) == "playing":
            i = bisect.bisect_right([x[0] for x in self.phase_log], t) - 1
            since = max([self.phase_log[i][0]] + [x for x in self.last_player_act if x <= t])
            limit = self.society.parameters["gameStuck"].seconds
            if t - since > limit:
                out.append({"kind": "game-stuck", "since": since,
                            "message": f"no player has acted for {t - since:.1f} s (> {limit:g} s): the h-ref decides a penalty or a stoppage (Appendix D, GameStuck)"})
        return out

    def state(self, t: float | None = None, limit: int = 200) -> dict:
        """The state at match time t (default: the latest event's time). It reads the records' times: the work
        grows with what is live around t and with `limit`, not with the length of the match."""
        t = self.now if t is None else t
        answer = self._answers.get((t, limit))
        if answer is None:
            answer = self._state(t, limit)
            if len(self._answers) >= 64:
                self._answers.clear()
            self._answers[t, limit] = answer
        return answer

    def _state(self, t: float, limit: int) -> dict:
        hi = bisect.bisect_right(self._ob_created, t)
        lo = bisect.bisect_left(self._ob_created, t - self._ob_span - 1e-9)
        lo = max(0, min(lo, hi - limit))
        seen = set(range(lo, hi))
        candidates = self.obligations[lo:hi] + [o for o in self._open_ended.values() if o.id - 1 not in seen and o.created_at <= t]
        for rec in self._pending_timers:  # timers due by t that no event has reached yet
            if rec.stopped_at is None and rec.fire_at <= t:
                candidates.append(self._virtual_timer(rec))
        rows = [o.as_dict(t) for o in candidates]
        active = [r for r in rows if r["status"] == "active"]
        violated = [r for r in rows if r["status"] == "violated"]
        fulfilled = [r for r in rows if r["status"] == "fulfilled"]
        inactive = [r for r in rows if r["status"] == "inactive"]
        n_fulfilled = bisect.bisect_right(self._fulfilled_times, t)
        n_violated = bisect.bisect_right(self._violation_times, t) + bisect.bisect_left(self._deadlines, (t, -1))
        n_created = hi + sum(1 for r in candidates if r.id == 0)
        scenes = self._scenes_at(t, limit)
        in_progress = [s for s in scenes if s["status"] == "in progress"]
        incomplete = [s for s in scenes if s["status"] == "incomplete"]
        done = [s for s in scenes if s["status"] == "complete"]
        n_complete = bisect.bisect_right(self._completed_times, t)
        n_incomplete = bisect.bisect_right(self._superseded_times, t)
        n_started = bisect.bisect_right(self._scene_started, t)
        clock = self.clock(t)
        score: dict[str, int] = {}
        for when, team in self.score_log:
            if when <= t:
                score[team] = score.get(team, 0) + 1
        return {
            "t": t,
            "last_seq": self.last_seq,
            "clock": clock,
            "score": score,
            "robots": self.robot_states(t),
            "contracts": self.roles_at(t),
            "penalties": [{"robot": p.robot, "penalty": p.penalty, "applied_at": p.applied_at, "ends_at": p.ends_at,
                           "ended_at": p.ended_at if p.ended_at is not None and p.ended_at <= t else None,
                           "warned_at": p.warned_at if p.warned_at is not None and p.warned_at <= t else None,
                           "active": p.active(t), "remaining": round(p.ends_at - t, 3) if p.active(t) and p.ends_at else None}
                          for p in self.penalties[-limit:] if p.applied_at <= t],
            "decisions": [d for d in self.decisions[-limit:] if d["t"] <= t],
            "requests": [r for r in self.requests[-limit:] if r["t"] <= t],
            "scenes": sorted(in_progress[-limit:] + incomplete[-limit:] + done[-limit:], key=lambda s: s["id"]),
            "counts": {"obligations_active": n_created - n_fulfilled - n_violated - len(inactive),
                       "obligations_violated": n_violated, "obligations_fulfilled": n_fulfilled,
                       "obligations_inactive": len(inactive), "scenes_in_progress": n_started - n_complete - n_incomplete,
                       "scenes_incomplete": n_incomplete, "scenes_complete": n_complete},
            "obligations": {"active": active, "violated": violated[-limit:], "fulfilled": fulfilled[-limit:], "inactive": inactive[-limit:]},
            "violations": violated[-limit:],
            "alerts": self.alerts(t),
        }

    def _scenes_at(self, t: float, limit: int) -> list[dict]:
        hi = bisect.bisect_right(self._scene_started, t)
        lo = bisect.bisect_left(self._scene_started, t - self._scene_span - 1e-9)
        lo = max(0, min(lo, hi - limit))
        seen = set(range(lo, hi))
        picked = self.scenes[lo:hi] + [s for s in self._unfinished.values() if s.id - 1 not in seen and s.started_at <= t]
        return [s.as_dict(t) for s in picked]

    def _virtual_timer(self, rec: TimerRecord) -> Obligation:
        return self._timer_obligation(rec, 0)

    def owed_by(self, agent: str, t: float | None = None) -> list[dict]:
        t = self.now if t is None else t
        return [o.as_dict(t) for o in self.obligations if agent in o.holders and o.status(t) == "active"]


def _compiled(society: Society) -> Compiled:
    from webapp.society.spec import load_society

    try:
        if load_society(society.rule_set) is society:
            return compiled_for(society.rule_set)
    except KeyError:
        pass
    return compile_society(society)


def fold(society: Society, contracts: Mapping[str, str], agents: Mapping[str, str], events: Iterable[EventView]) -> Monitor:
    """The monitor after all events, replayed in match-time order; corrected events are replaced."""
    events = list(events)
    corrected = {e.corrects_seq for e in events if e.corrects_seq is not None}
    monitor = Monitor(society, contracts, agents)
    for e in sorted(events, key=lambda e: (e.t, e.seq)):
        if e.seq in corrected:
            continue
        monitor.apply(e)
    return monitor
