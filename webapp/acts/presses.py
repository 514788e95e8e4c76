"""The presses a principal may make now: one typed, state-aware list of concrete acts, as GameController 3 offers
its actions (each says whether it is legal in the game as it stands, and why not).

Each press is an act with its arguments bound, its words, and its legality at this moment. The console renders
these presses and the API serves the same list (`GET /api/matches/{id}/presses`), so a page never puts an act
together itself. The groups are:

- `game`, the GC-op's: the rule set's game states, each legal only after the state it follows; the end of half;
  a timeout. They are hidden while a GameController feeds the match, because then it records them.
- `situation`, the h-ref's: the kick-off and the goal for either team; the a-ref's ball at the centre.
- `penalty`, the h-ref's: one decision per violation of the norm library, with its sanction, once a robot has
  been chosen.
- `request`, the h-ref's: accept or reject each open request.

What the agent owes comes from the monitor's obligations (`monitor.legal`). Nothing here reads a clock or the
store.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field
from typing import Any

from webapp.monitor.game_rules import GameRules
from webapp.monitor.wording import filled_words
from webapp.society.spec import Society

SIDES = ("home", "away")


@dataclass(frozen=True)
class Press:
    key: str  # stable across refreshes: the page's id for it, and part of its idempotency
    group: str
    act: str
    args: dict[str, Any]
    label: str  # the button's words
    words: str  # the act in words
    legal: bool = True
    why_not: str | None = None
    confirm: str | None = None
    choose: dict[str, list[str]] = field(default_factory=dict)  # arguments the press still needs, with choices

    def as_json(self) -> dict:
        return asdict(self)


def _words(society: Society, act: str, args: Mapping[str, Any]) -> str:
    spec = society.acts.get(act)
    return filled_words(spec.words, args) if spec is not None and spec.words else act


def _successors(rules: GameRules) -> dict[str, tuple[str, ...]]:
    """Which state may follow which: the states in their order, playing back to ready (after a goal) or on to
    finished, and the next half's start after finished."""
    order = list(rules.states)
    nxt: dict[str, list[str]] = {s: [] for s in order}
    for a, b in itertools.pairwise(order):
        nxt[a].append(b)
    for running in rules.running:
        for back in ("ready", rules.mercy_state):
            if back in nxt and back not in nxt[running]:
                nxt[running].append(back)
    if rules.next_half_from and rules.next_half_to:
        nxt.setdefault(rules.next_half_from, []).append(rules.next_half_to)
    return {k: tuple(v) for k, v in nxt.items()}


def game_presses(society: Society, rules: GameRules, phase: str, game_phase: str | None) -> list[Press]:
    """The GC-op's presses for the game, legal by the state the game is in."""
    follows = _successors(rules)
    legal_next = follows.get(phase, ())
    out = []
    for state in rules.states:
        if state == rules.initial:
            continue
        args: dict[str, Any] = {"receiver": "Robots", "content": f"'{state}'"}
        allowed = state in legal_next
        why = None if allowed else f"the game is in {phase}; {state} comes after {' or '.join(_before(follows, state))}"
        confirm = "Finish? Play stops and the half's clock stands." if state == rules.mercy_state else None
        words = _words(society, rules.state_act, args)
        out.append(
            Press(f"game-{state}", "game", rules.state_act, args, state.capitalize(), words, allowed, why, confirm)
        )
    for selector in rules.half_next:
        args = dict(selector.args)
        allowed = phase == rules.next_half_from
        out.append(
            Press("game-half", "game", selector.act, args, "End of half", _words(society, selector.act, args), allowed,
                  None if allowed else f"the half ends once the game is {rules.next_half_from}")
        )  # fmt: skip
    if rules.phase_act and rules.timeout_phase:
        args = {"receiver": "society", "content": f"{rules.phase_predicate}({rules.timeout_phase})"}
        allowed = phase not in rules.running and game_phase != rules.timeout_phase
        why = (
            None
            if allowed
            else ("a timeout is taken while play stands" if phase in rules.running else "already in a timeout")
        )
        words = _words(society, rules.phase_act, args)
        out.append(Press("game-timeout", "game", rules.phase_act, args, "Timeout", words, allowed, why))
    return out


def _before(follows: Mapping[str, Sequence[str]], state: str) -> list[str]:
    return [a for a, nxt in follows.items() if state in nxt] or ["nothing"]


def situation_presses(society: Society, rules: GameRules, phase: str, teams: Mapping[str, str]) -> list[Press]:
    """The h-ref's kick-off and goal presses for either team (Appendix B, GameSituation)."""
    out = []
    act = rules.goal_act or "inform"
    for side in SIDES:
        name = teams.get(side, side)
        args = {"receiver": "society", "content": f"gameSituation(KickOff, {side})"}
        allowed = phase not in rules.running
        out.append(
            Press(f"kick-off-{side}", "situation", act, args, f"Kick-off {name}", _words(society, act, args), allowed,
                  None if allowed else "a kick-off is announced before play, not while the game is playing")
        )  # fmt: skip
    for side in SIDES:
        name = teams.get(side, side)
        args = {"receiver": "society", "content": f"gameSituation({rules.goal_situation}, {side})"}
        allowed = phase in rules.running
        out.append(
            Press(f"goal-{side}", "situation", act, args, f"Goal {name}", _words(society, act, args), allowed,
                  None if allowed else f"a goal is scored in {' or '.join(sorted(rules.running))}, not in {phase}")
        )  # fmt: skip
    return out


def penalty_presses(society: Society, robot: str | None, robots: Sequence[str]) -> list[Press]:
    """The h-ref's decision: a robot, then its violation; the sanction is the norm library's for it."""
    out, seen = [], set()
    for norm in society.violations:
        sanction = sanction_of(society, norm.id, norm.sanction)
        if norm.id in seen or sanction is None:
            continue  # one press per violation (its first form); a decision left to the h-ref is no press
        seen.add(norm.id)
        args = {"robot": robot or "", "violation": norm.id, "penalty": sanction}
        out.append(
            Press(f"penalty-{norm.id}", "penalty", "decide-penalty", args, norm.name or norm.id,
                  _words(society, "decide-penalty", args) if robot else f"decide {norm.id} ({norm.sanction})",
                  robot is not None, None if robot else "choose the robot first", None,
                  {} if robot else {"robot": list(robots)})
        )  # fmt: skip
    return out


def sanction_of(society: Society, violation: str, default: str) -> str | None:
    """The rule set's sanction for a violation: the penalty its GameController gives it (the newest version's
    table), else the norm library's default (its first alternative that is a penalty of the rule set)."""
    tables = society.gamecontroller.penalties
    for version in sorted(tables, reverse=True):
        for entry in tables[version].values():
            if entry.violation == violation and entry.penalty and entry.penalty in society.penalties:
                return entry.penalty
    return next((p.strip() for p in default.split(" OR ") if p.strip() in society.penalties), None)


def request_presses(society: Society, requests: Sequence[Any]) -> list[Press]:
    """Accept or reject, for each request not decided yet (Tables B.5 to B.7)."""
    out = []
    for r in requests:
        if r.decision is not None:
            continue
        for decision in ("accept", "reject"):
            args = {"applicant": r.by, "request": r.request, "decision": decision}
            out.append(
                Press(f"request-{r.seq}-{decision}", "request", "decide-request", args,
                      f"{decision.capitalize()} {r.by}'s {r.request}", _words(society, "decide-request", args))
            )  # fmt: skip
    return out


def presses_for(
    society: Society,
    rules: GameRules,
    role: str | None,
    acts: Sequence[str],
    state: Any,
    robots: Sequence[str],
    teams: Mapping[str, str],
    gamecontroller: bool,
    robot: str | None = None,
) -> list[Press]:
    """Every press the role may make now (`acts`: the acts of its role), state-aware."""
    phase, out = state.clock.phase, list[Press]()
    if role is None:
        return out
    if rules.state_act in acts and not gamecontroller and role == _game_role(society):
        out += game_presses(society, rules, phase, state.clock.game_phase)
    if "decide-penalty" in acts:
        if not gamecontroller:
            out += situation_presses(society, rules, phase, teams)
        out += penalty_presses(society, robot, robots)
    if "decide-request" in acts:
        out += request_presses(society, state.requests)
    if "place" in acts and not gamecontroller:
        # Table C.7 λ2: in set the a-ref places the ball at the centre for the kick-off
        args = {"object": "ball", "pos": "center"}
        allowed = phase in ("ready", "set")
        out.append(
            Press("ball-center", "situation", "place", args, "Ball at the centre", _words(society, "place", args),
                  allowed, None if allowed else "the ball is placed for a kick-off, in ready or set")
        )  # fmt: skip
    return out


def _game_role(society: Society) -> str:
    return society.gamecontroller.actor or "GC-op"
