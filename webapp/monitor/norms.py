"""Norms and their instances: obligations triggered by acts, fulfilled by acts, violated at their deadline or by
the act that made them impossible; prohibitions violated by the forbidden act.

Semantics (HOUSE.md, "Monitor semantics"): a deadline is inclusive; a norm has one instance per trigger and
bindings while that instance is active (a second trigger with the same bindings creates none; other bindings
get their own); an aim done before the trigger does not count; a violation is stamped at its deadline; an aim
done after the violation leaves it violated and records the late fulfilment. An instance that is fulfilled (on
time or late) or can no longer be (its event deadline happened) leaves every index, so the cost of an event does
not grow with the match.
"""

from __future__ import annotations

import bisect
import heapq
import math
from collections import defaultdict
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import cast

from pydantic import TypeAdapter

from webapp.monitor import state as out
from webapp.monitor.matching import ActPattern, EventPlan, Matcher
from webapp.monitor.rules import MonitorRules, Rule
from webapp.monitor.timeline import Log, Spans
from webapp.monitor.wording import event_text, filled_texts, ordinal, sentence
from webapp.society import language as lang


@dataclass(eq=False, slots=True)
class Instance:
    """One instance of a norm, with the times of everything that happened to it."""

    id: str
    order: int
    rule: Rule
    bindings: Mapping[str, str]  # never changed: an event's plan may hand the same bindings to many instances
    holders: Sequence[str]  # never changed, like the bindings
    trigger_seq: int | None
    trigger: str | None  # None: the rule's trigger with the bindings, written when first asked
    created_at: float
    deadline: float | None
    roles: Mapping[str, str] | None  # the contracts in force when it began: who may take a role it names
    done: list[tuple[int, float] | None]  # when each aim was done, by its place
    texts: tuple | None = None  # (aims, owed acts), written when first asked: most instances are never shown
    fulfilled_at: float | None = None
    closing_seq: int | None = None
    violated_at: float | None = None  # by an event: the event deadline happened, or the forbidden act
    violated_by: int | None = None
    late_at: float | None = None
    settled: tuple[float, out.Obligation] | None = None  # its answer from a time on, until it changes again

    def changed(self) -> None:
        self.settled = None

    def violation_time(self) -> float | None:
        if self.violated_at is not None:
            return self.violated_at
        if self.deadline is not None and (self.fulfilled_at is None or self.fulfilled_at > self.deadline):
            return self.deadline
        return None

    def status(self, t: float) -> str:
        if self.fulfilled_at is not None and self.fulfilled_at <= t:
            return "fulfilled"
        if self.violated_at is not None and self.violated_at <= t:
            return "violated"
        if self.deadline is not None and t > self.deadline:
            return "violated"
        return "active"

    def model(self, t: float, matcher: Matcher, texts: dict) -> out.Obligation:
        found = self.answer(t, matcher, texts)
        return found if isinstance(found, out.Obligation) else self.keep(t, OBLIGATIONS.validate_python([found])[0])

    def answer(self, t: float, matcher: Matcher, texts: dict) -> out.Obligation | dict:
        """Its answer at t: the kept model while nothing changes it, else the model's fields, to be validated with
        the other fresh answers of a question at once (one call into pydantic for many obligations)."""
        if self.settled is not None and t >= self.settled[0]:
            return self.settled[1]
        if self.texts is None:
            # what the rule asks, in words, with its bindings: the same for every instance of the rule with these
            # bindings under the same contracts (the roles an owed act names are chosen among their agents)
            # the rule by identity: a robot timer's and a count's rules are made for one instance, the robot in
            # their aims, and share their ids with the others of their kind
            key = (id(self.rule), tuple(self.bindings.items()), id(self.roles))
            shared = texts.get(key)
            if shared is None or shared[0] is not self.rule or shared[1] is not self.roles:
                shared = texts[key] = (
                    self.rule,
                    self.roles,
                    *filled_texts(matcher, self.rule, self.bindings, self.roles, texts),
                )
            _, _, aims, owed, described = shared
            self.texts = (aims, owed, self.trigger if self.trigger is not None else described)
        aims, owed, trigger = self.texts
        status = self.status(t)
        missing = [o for o, d in zip(owed, self.done, strict=False) if d is None or d[1] > t]
        return {
            "sentence": sentence(
                self.holders, self.rule.kind, missing if status == "active" else owed, self.deadline, status
            ),
            "id": self.id,
            "norm": self.rule.id,
            "kind": self.rule.kind,
            "text": self.rule.text,
            "source": self.rule.source,
            "bindings": self.bindings,
            "holders": self.holders,
            "trigger_seq": self.trigger_seq,
            "trigger": trigger,
            "created_at": self.created_at,
            "deadline": self.deadline,
            "deadline_text": self.rule.deadline_text,
            "status": status,
            "aims": aims,
            "missing": missing,
            "closing_seq": self.closing_seq if status == "fulfilled" else None,
            "fulfilled_at": self.fulfilled_at if status == "fulfilled" else None,
            "violated_at": self.violation_time() if status == "violated" else None,
            "violated_by": self.violated_by if status == "violated" else None,
            "late_fulfilment_at": self.late_at if self.late_at is not None and self.late_at <= t else None,
            "remaining": round(self.deadline - t, 3) if status == "active" and self.deadline is not None else None,
        }

    def keep(self, t: float, answer: out.Obligation) -> out.Obligation:
        """The validated answer; once closed, the same at every later t until an act changes it (a late
        fulfilment), so it is kept from the time of the newest record it shows."""
        if answer.status != "active":
            times = [self.created_at, *(d[1] for d in self.done if d is not None)]
            times += [x for x in (self.fulfilled_at, self.violated_at, self.late_at) if x is not None]
            if answer.status == "violated" and self.violated_at is None and self.deadline is not None:
                times.append(math.nextafter(self.deadline, math.inf))
            if t >= max(times):
                self.settled = (max(times), answer)
        return answer


OBLIGATIONS = TypeAdapter(list[out.Obligation])


def answers(instances: list[Instance], t: float, matcher: Matcher, texts: dict) -> list[out.Obligation]:
    """The instances' answers at t, the fresh ones validated in one call."""
    found = [i.answer(t, matcher, texts) for i in instances]
    fresh = [k for k, a in enumerate(found) if isinstance(a, dict)]
    for k, model in zip(fresh, OBLIGATIONS.validate_python([found[k] for k in fresh]), strict=True):
        found[k] = instances[k].keep(t, model)
    return cast(list[out.Obligation], found)


class NormBook:
    """The instances of every monitored norm of a rule set, fed events in match-time order."""

    def __init__(self, rules: MonitorRules, matcher: Matcher):
        self.matcher = matcher
        self.instances: list[Instance] = []
        self._triggers: dict[str, list[Rule]] = defaultdict(list)
        self._prohibitions: dict[str, list[Rule]] = defaultdict(list)
        self._rules_by_aim: dict[str, list[Rule]] = defaultdict(list)
        self._rules_by_deadline: dict[str, list[Rule]] = defaultdict(list)
        for rule in rules.rules:
            if rule.kind == "obligation" and rule.trigger is not None:
                self._triggers[rule.trigger.act].append(rule)
                for act in {a.act for a in rule.aims}:
                    self._rules_by_aim[act].append(rule)
                if rule.deadline_event is not None:
                    self._rules_by_deadline[rule.deadline_event.act].append(rule)
            elif rule.kind == "prohibition":
                for act in {a.act for a in rule.aims}:
                    self._prohibitions[act].append(rule)
        # the aims an event's plan knows (`fits`); a robot timer's obligation has an aim of its own, matched unplanned
        self._planned_aims = frozenset(id(a) for rs in self._rules_by_aim.values() for r in rs for a in r.aims)
        # the instances an event may advance: by the aim they still wait for (an aim `fits` knows, by identity;
        # other aims by their act), and by the deadline event they watch; how many wait for each act
        self._by_aim: dict[int, dict[str, Instance]] = defaultdict(dict)
        self._unplanned: dict[str, dict[str, Instance]] = defaultdict(dict)
        self._awaiting: dict[str, int] = defaultdict(int)
        self._watching: dict[str, dict[str, Instance]] = defaultdict(dict)
        self._current: dict[tuple, Instance] = {}  # (norm, bindings) -> its newest instance
        self._deadlines: list[tuple[float, int, Instance]] = []  # a heap of time bounds still to pass
        self.next_deadline = math.inf  # the first of them: an event before it passes none
        self._created: list[float] = []
        self._fulfilled: Log[Instance] = Log()
        self._violated_timed: Log[Instance] = Log()  # by their time deadline: violated just after it
        self._violated_by_event: Log[Instance] = Log()  # by an act: violated from that act on
        self._active = Spans[Instance]()
        self._texts: dict[tuple, tuple] = {}  # (norm, trigger, bindings) -> the texts its instances show
        self._counts: dict[str, list] = defaultdict(list)
        for count in rules.counts:
            self._counts[count.act].append(count)
        self._counted: dict[tuple, int] = {}
        self._roles: Mapping[str, str] = {}  # the contracts in force at the event being applied
        self.counted_acts = frozenset(self._counts)

    # ------------------------------------------------------------------------------------------ folding

    def advance(self, t: float) -> None:
        """Time bounds passed before t are violated: no event earlier than t is still to come."""
        while self._deadlines and self._deadlines[0][0] < t:
            deadline, _, inst = heapq.heappop(self._deadlines)
            if inst.fulfilled_at is None and inst.violated_at is None:
                self._violated_timed.add(deadline, inst)
        self.next_deadline = self._deadlines[0][0] if self._deadlines else math.inf

    def apply(self, event, roles: Mapping[str, str], plan: EventPlan) -> None:
        self._roles = roles
        if self._awaiting.get(event.act):
            self._fulfil(event, roles, plan.fits)
        if self._watching.get(event.act):
            self._deadline_events(event, roles, plan.fits)
        if plan.triggers:
            self._trigger(event, plan.triggers)
        if event.act in self._prohibitions:
            self._prohibit(event, roles)

    def fits(self, event, roles: Mapping[str, str]) -> frozenset[int]:
        """The aims and deadline events of this act that the event could be an instance of, by identity (a part
        of its plan)."""
        patterns = {id(a): (a, r) for r in self._rules_by_aim.get(event.act, ()) for a in r.aims if a.act == event.act}
        patterns |= {
            id(r.deadline_event): (r.deadline_event, r)
            for r in self._rules_by_deadline.get(event.act, ())
            if r.deadline_event is not None
        }
        return frozenset(k for k, (p, r) in patterns.items() if self.matcher.could_match(p, event, roles, r.variables))

    def triggers(self, event, roles: Mapping[str, str]) -> tuple:
        """The norms the event triggers, with their bindings, keys and holders (a part of its plan), written with
        tokens for the event's opaque values (a coach message's text): the same for every event of its shape."""
        forward, _ = self.matcher.tokens(event)
        found = []
        for rule in self._triggers.get(event.act, ()):
            if rule.trigger is None:  # indexed by its trigger's act, so it has one
                continue
            bindings = self.matcher.match(rule.trigger, event, roles, {}, rule.variables, rule.domains)
            if bindings is not None:
                holders = self.matcher.holders(rule.holder, roles, bindings, rule.variables)
                bindings = {k: forward.get(v, v) for k, v in bindings.items()}
                key = (rule.id, tuple(sorted(bindings.items())))
                found.append((rule, bindings, key, tuple(forward.get(h, h) for h in holders)))
        return tuple(found)

    def _fulfil(self, event, roles: Mapping[str, str], fits: frozenset[int]) -> None:
        found: dict[str, Instance] = {}
        sources = 0
        for key in fits:
            waiting = self._by_aim.get(key)
            if waiting:
                found.update(waiting)
                sources += 1
        unplanned = self._unplanned.get(event.act)
        if unplanned:
            found.update(unplanned)
            sources += 1
        if not found:
            return
        seq, act, actor, match, planned = event.seq, event.act, event.actor, self.matcher.match, self._planned_aims
        # in the order they began, as every record of the book is kept
        for inst in found.values() if sources == 1 else sorted(found.values(), key=lambda i: i.order):
            if inst.trigger_seq == seq:
                continue  # an aim done before (or by) the trigger does not count
            if inst.holders and actor not in inst.holders:
                continue
            progressed = False
            rule, done = inst.rule, inst.done
            for i, aim in enumerate(rule.aims):
                if (
                    done[i] is None
                    and aim.act == act
                    and (id(aim) in fits or id(aim) not in planned)
                    and match(aim, event, roles, inst.bindings, rule.variables, rule.domains) is not None
                ):
                    done[i] = (seq, event.t)
                    progressed = True
            if not progressed:
                continue
            inst.changed()
            if None not in inst.done:
                if inst.deadline is not None and event.t > inst.deadline:
                    inst.late_at = event.t
                else:
                    inst.fulfilled_at, inst.closing_seq = event.t, event.seq
                    self._fulfilled.add(event.t, inst)
                self._retire(inst, event.t)
            else:
                self._unwait(inst, event.act)

    def _wait(self, inst: Instance) -> None:
        for i, aim in enumerate(inst.rule.aims):
            if inst.done[i] is None:
                waiting = self._by_aim[id(aim)] if id(aim) in self._planned_aims else self._unplanned[aim.act]
                if inst.id not in waiting:
                    waiting[inst.id] = inst
                    self._awaiting[aim.act] += 1

    def _unwait(self, inst: Instance, act: str | None = None) -> None:
        """It waits no more for its aims of `act` that are done (for none of its aims, without `act`)."""
        for i, aim in enumerate(inst.rule.aims):
            if act is not None and (aim.act != act or inst.done[i] is None):
                continue
            planned = id(aim) in self._planned_aims
            waiting = self._by_aim.get(id(aim)) if planned else self._unplanned.get(aim.act)
            if (
                not planned
                and act is not None
                and any(d is None and a.act == act for a, d in zip(inst.rule.aims, inst.done, strict=True))
            ):
                continue  # still waits for another aim of that act
            if waiting is not None and waiting.pop(inst.id, None) is not None:
                self._awaiting[aim.act] -= 1

    def _deadline_events(self, event, roles: Mapping[str, str], fits: frozenset[int]) -> None:
        for inst in list(self._watching[event.act].values()):
            if inst.trigger_seq == event.seq or id(inst.rule.deadline_event) not in fits:
                continue
            deadline = inst.rule.deadline_event
            if (
                deadline is not None
                and self.matcher.match(deadline, event, roles, inst.bindings, inst.rule.variables) is not None
            ):
                # the act the aim had to come before: the aim is impossible now, the instance is violated once
                inst.violated_at, inst.violated_by = event.t, event.seq
                inst.changed()
                self._violated_by_event.add(event.t, inst)
                self._retire(inst, event.t)

    def _trigger(self, event, triggers: tuple) -> None:
        _, back = self.matcher.tokens(event)
        for rule, bindings, key, holders in triggers:
            if back:
                bindings = {k: back.get(v, v) for k, v in bindings.items()}
                key = (rule.id, tuple(sorted(bindings.items())))
                holders = tuple(back.get(h, h) for h in holders)
            current = self._current.get(key)
            if current is not None and current.status(event.t) == "active":
                continue  # one instance per trigger and bindings while it is active
            deadline = event.t + rule.deadline_seconds if rule.deadline_seconds is not None else None
            inst = self._new(f"{rule.id}@{event.seq}", rule, bindings, holders, event.seq, None, event.t, deadline)
            self._register(inst, key)

    def _prohibit(self, event, roles: Mapping[str, str]) -> None:
        for rule in self._prohibitions.get(event.act, ()):
            for i, aim in enumerate(rule.aims):
                if aim.act != event.act:
                    continue
                bindings = self.matcher.match(aim, event, roles, {}, rule.variables, rule.domains)
                if bindings is None:
                    continue
                holders = self.matcher.holders(rule.holder, roles, bindings, rule.variables)
                if holders and event.actor not in holders:
                    continue
                inst = self._new(
                    f"{rule.id}@{event.seq}" + (f".{i + 1}" if i else ""),
                    rule,
                    bindings,
                    [event.actor],
                    event.seq,
                    event_text(event),
                    event.t,
                    None,
                )
                inst.done = [(event.seq, event.t)]
                inst.violated_at, inst.violated_by, inst.closing_seq = event.t, event.seq, event.seq
                self._violated_by_event.add(event.t, inst)

    def count(self, event, team: str, half: int, state: str = "") -> None:
        """A decision of a counted violation: at an escalating count of the team (in the half) the decision must
        name the escalated sanction; it fulfils the count's instance, or violates it, at once. A rule counting in
        some game states only skips a decision taken in another."""
        for rule in self._counts.get(event.act, ()):
            if event.args.get("violation") != rule.violation:
                continue
            if rule.in_states and state not in rule.in_states:
                continue
            key = (rule.id, team, half if rule.per_half else 0)
            n = self._counted[key] = self._counted.get(key, 0) + 1
            if not rule.escalates(n):
                continue
            robot = str(event.args.get("robot", ""))
            aim = ActPattern(
                lang.Name("h-ref"),
                rule.act,
                (lang.Name(robot), lang.Name(rule.violation), lang.Name(rule.escalated)),
                (),
                f"DONE(h-ref, {rule.act}({robot}, {rule.violation}, {rule.escalated}))",
            )
            text = (
                f"IF DONE(h-ref, {rule.act}(B, {rule.violation}, P)) AND count({rule.violation}, team(B)"
                f"{', half' if rule.per_half else ''}) = {n} THEN OBLIGED(h-ref, {rule.act}(B, "
                f"{rule.violation}, {rule.escalated}))"
            )
            norm = Rule(
                rule.id,
                "obligation",
                text,
                rule.source,
                lang.Name("h-ref"),
                None,
                (aim,),
                None,
                None,
                "",
                frozenset(),
                (),
            )
            inst = self._new(
                f"{rule.id}@{event.seq}",
                norm,
                {"B": robot, "count": str(n)},
                [event.actor],
                event.seq,
                f"{event_text(event)}: the {ordinal(n)} {rule.violation} of {team}"
                + (f" in half {half}" if rule.per_half else ""),
                event.t,
                None,
            )
            inst.done = [(event.seq, event.t) if event.args.get("penalty") == rule.escalated else None]
            if inst.done[0] is not None:
                inst.fulfilled_at, inst.closing_seq = event.t, event.seq
                self._fulfilled.add(event.t, inst)
            else:
                inst.violated_at, inst.violated_by = event.t, event.seq
                self._violated_by_event.add(event.t, inst)

    def fire_timer(self, timer, robot: str, started_at: float, start_seq: int, roles: Mapping[str, str]) -> None:
        """A robot condition lasted past its bound: the head referee owes the penalty the norm library names."""
        self._roles = roles
        inst = self.timer_instance(timer, robot, started_at, start_seq, roles)
        self._register(inst, (inst.rule.id, robot, start_seq))

    def timer_instance(
        self, timer, robot: str, started_at: float, start_seq: int, roles: Mapping[str, str], order: int | None = None
    ) -> Instance:
        fire_at = started_at + timer.after
        aim = ActPattern(
            lang.Name("h-ref"),
            "decide-penalty",
            (lang.Name(robot), lang.Name(timer.violation), None),
            (),
            f"DONE(h-ref, decide-penalty({robot}, {timer.violation}, {timer.penalty}))",
        )
        text = (
            f"IF NOT DONE({robot}, {timer.stop}) BEFORE ${timer.after_param} "
            f"THEN OBLIGED(h-ref, decide-penalty({robot}, {timer.violation}, {timer.penalty}))"
        )
        rule = Rule(
            f"timer:{timer.id}",
            "obligation",
            text,
            timer.source,
            lang.Name("h-ref"),
            None,
            (aim,),
            None,
            None,
            "",
            frozenset(),
            (),
        )
        holders = self.matcher.holders(lang.Name("h-ref"), roles, {}, frozenset())
        return self._new(
            f"timer:{timer.id}:{robot}@{start_seq}",
            rule,
            {"robot": robot},
            holders,
            start_seq,
            f"{robot}: {timer.start} at {started_at:g}, no {timer.stop} by {fire_at:g}",
            fire_at,
            None,
            register=order is None,
        )

    def _new(
        self,
        ident: str,
        rule: Rule,
        bindings: Mapping[str, str],
        holders: Sequence[str],
        trigger_seq: int | None,
        trigger: str | None,
        created_at: float,
        deadline: float | None,
        register: bool = True,
    ) -> Instance:
        inst = Instance(
            ident,
            len(self.instances) if register else -1,
            rule,
            bindings,
            holders,
            trigger_seq,
            trigger,
            created_at,
            deadline,
            self._roles,
            [None] * len(rule.aims),
        )
        if register:
            self.instances.append(inst)
            self._created.append(created_at)
        return inst

    def _register(self, inst: Instance, key: tuple) -> None:
        self._current[key] = inst
        self._wait(inst)
        if inst.rule.deadline_event is not None:
            self._watching[inst.rule.deadline_event.act][inst.id] = inst
        if inst.deadline is not None:
            heapq.heappush(self._deadlines, (inst.deadline, inst.order, inst))
            self.next_deadline = self._deadlines[0][0]
            self._active.add(inst.created_at, inst.deadline, inst)
        else:
            self._active.open(inst.id, inst.created_at, inst)

    def _retire(self, inst: Instance, t: float) -> None:
        """No act can fulfil the instance any more (or it is fulfilled): it leaves every index."""
        self._unwait(inst)
        if inst.rule.deadline_event is not None:
            self._watching[inst.rule.deadline_event.act].pop(inst.id, None)
        self._active.close(inst.id, t)

    # ------------------------------------------------------------------------------------------ questions

    def at(
        self, t: float, limit: int, due_timers: list[Instance]
    ) -> tuple[out.Obligations, list[out.Obligation], dict[str, int]]:
        """The obligations at t: every active one, the newest `limit` fulfilled and violated, and whole counts.
        `due_timers` are the robot conditions past their bound at t that no event has reached yet."""
        pending = [i for d, _, i in self._deadlines if d < t and i.fulfilled_at is None and i.violated_at is None]
        active = [i for i in self._active.at(t) if i.created_at <= t and i.status(t) == "active"]
        active = sorted(
            active + due_timers, key=lambda i: (i.created_at, i.order if i.order >= 0 else len(self.instances))
        )
        violated = sorted(
            self._violated_timed.last(math.nextafter(t, -math.inf), limit)
            + self._violated_by_event.last(t, limit)
            + pending,
            key=lambda i: (i.violation_time(), i.order),
        )[-limit:]
        fulfilled = self._fulfilled.last(t, limit)
        n_created = bisect.bisect_right(self._created, t) + len(due_timers)
        n_fulfilled = self._fulfilled.count(t)
        n_violated = bisect.bisect_left(self._violated_timed.times, t) + self._violated_by_event.count(t) + len(pending)
        counts = {
            "obligations_active": n_created - n_fulfilled - n_violated,
            "obligations_violated": n_violated,
            "obligations_fulfilled": n_fulfilled,
        }
        shown = answers(active + violated + fulfilled, t, self.matcher, self._texts)
        a, v = len(active), len(active) + len(violated)
        violations = shown[a:v]
        board = out.Obligations.model_construct(active=shown[:a], violated=violations, fulfilled=shown[v:])
        return board, violations, counts
