"""The role timeline: which role each agent enacts at each match time (thesis 3.2.3, 3.5.2).

The initial social contracts hold from the start; each role switch or swap, an event, changes them from its
time on. The contracts, the monitor and the pages all read roles at t here, so they agree.
"""

from __future__ import annotations

import bisect
from collections.abc import Iterable, Mapping
from typing import Any, NamedTuple, Protocol

from webapp.society.vocabulary import SWITCH_ACTS

__all__ = ["SWITCH_ACTS", "RoleTimeline", "switch_changes"]


class SwitchEvent(Protocol):
    """What the timeline reads of a switch (read-only, so a stored event, a replayed one and a Switch all are)."""

    @property
    def t(self) -> float: ...
    @property
    def seq(self) -> int: ...
    @property
    def act(self) -> str: ...
    @property
    def args(self) -> Any: ...


class Switch(NamedTuple):
    """A switch as the store reads it for the timeline: only what the timeline keeps."""

    t: float
    seq: int
    act: str
    args: Any


def switch_changes(act: str, args: Mapping) -> dict[str, str]:
    """The roles a switch or a swap gives: agent -> its new role."""
    if act == "switch-role":
        return {args["agent"]: args["to"]}
    if act == "swap-roles":
        a, b = args["agents"]
        ra, rb = args["roles"]
        return {a: rb, b: ra}
    return {}


class RoleTimeline:
    """The contracts in force over match time. Each state is a mapping of its own, never changed once made (the
    monitor's matcher tells contracts apart by identity); callers read it and do not change it."""

    def __init__(self, initial: Mapping[str, str], switches: Iterable[SwitchEvent] = ()):
        self.initial: dict[str, str] = dict(initial)
        self.times: list[float] = [float("-inf")]
        self.states: list[dict[str, str]] = [self.initial]
        self.switches: list[SwitchEvent] = []
        for event in sorted(switches, key=lambda e: (e.t, e.seq)):
            self.add(event)

    def add(self, event: SwitchEvent) -> dict[str, str]:
        """Take in a switch; answers the newest contracts. One earlier than the newest rebuilds the later states."""
        if event.t < self.times[-1]:
            switches = sorted([*self.switches, event], key=lambda e: (e.t, e.seq))
            self.times, self.states, self.switches = self.times[:1], self.states[:1], []
            for e in switches:
                self.add(e)
            return self.newest
        roles = {**self.states[-1], **switch_changes(event.act, event.args)}
        self.times.append(event.t)
        self.states.append(roles)
        self.switches.append(event)
        return roles

    @property
    def newest(self) -> dict[str, str]:
        return self.states[-1]

    def at(self, t: float) -> dict[str, str]:
        """The contracts in force at t: every switch at or before t has happened."""
        return self.states[bisect.bisect_right(self.times, t) - 1]

    def role_of(self, agent: str, t: float) -> str | None:
        return self.at(t).get(agent)

    def holder(self, role: str, t: float) -> str | None:
        """The agent that enacts a role at t (the first by key, where several do)."""
        return next((a for a, r in sorted(self.at(t).items()) if r == role), None)

    def segments(self, players: Iterable[str], end: float) -> dict[str, list[tuple[float, float, str]]]:
        """Each player's roles as segments [t0, t1), for drawing."""
        out: dict[str, list[tuple[float, float, str]]] = {}
        for agent in players:
            spans: list[tuple[float, float, str]] = []
            start, role = 0.0, self.initial.get(agent)
            for t, roles in zip(self.times[1:], self.states[1:], strict=True):
                if roles.get(agent) != role:
                    if role is not None:
                        spans.append((start, t, role))
                    start, role = t, roles.get(agent)
            if role is not None:
                spans.append((start, end, role))
            out[agent] = spans
        return out
