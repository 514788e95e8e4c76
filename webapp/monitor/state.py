"""The monitor's answer: the state of a match at a time t, as typed models.

Every page, the console's legal acts, the pitch and the coach page read these models; `/state` answers them
and the OpenAPI schema describes them. Each value is what held at t: nothing recorded after t shows here.
"""

from __future__ import annotations

from pydantic import BaseModel, Field


class Shootout(BaseModel):
    """The penalty shoot-out at t: its goals apart from the match's, the shots each team has taken, the shot under
    way and its seconds (each shot's time runs in playing)."""

    goals: dict[str, int] = Field(default_factory=dict)
    shots: dict[str, int] = Field(default_factory=dict)
    shot_team: str | None = None
    shot_remaining: float | None = None
    sudden_death: bool = Field(False, description="whether the shots are past those a team takes before sudden death")


class Clock(BaseModel):
    half: int = Field(description="1, 2, ... (overtime and shoot-out continue the count)")
    phase: str = Field(
        description="the game state the GC-op announced last: initial, ready, set, playing, finished, ..."
    )
    running: bool = Field(description="whether the half's clock runs in this state")
    stopped: bool = Field(False, description="play is stopped (the HSL's): no clock runs until it is resumed")
    played: float = Field(description="seconds of the half played")
    remaining: float = Field(description="seconds of the half left")
    set_play: str | None = Field(
        None, description="the set play under way at t (kickIn, goalKick, ...), where the rule set has them"
    )
    set_play_team: str | None = None
    set_play_remaining: float | None = Field(
        None, description="seconds of the set play left (a set play that counts from playing stands until then)"
    )
    game_phase: str | None = Field(None, description="the game's phase announced last: timeout, penaltyShootout, ...")
    kick_off: str | None = Field(
        None, description="the team of the kick-off announced last (in a shoot-out: the shooter)"
    )
    long: bool = Field(False, description="a long game (a play-off): the clock stands in ready and set")
    shootout: Shootout | None = None
    illegal_communication: list[str] = Field(
        default_factory=list, description="the teams whose illegal communication set their score to 0 for good"
    )


class OwedAct(BaseModel):
    """An act an obligation asks for, with the arguments its bindings fill in (the console offers it as is)."""

    act: str
    actor: str = Field(description="who must do it: a role, or the agent it is bound to")
    args: dict[str, str] = Field(description="the act's arguments that the obligation fixes")
    among: dict[str, list[str]] = Field(
        default_factory=dict, description="arguments the norm gives as a role: the agents who enact it, to choose from"
    )
    text: str = Field(
        description="the act with the bound agents and values, e.g. apply-penalty(b3, standardRemovalPenalty)"
    )
    words: str = Field("", description="the act in words: apply standardRemovalPenalty to b3")


class Obligation(BaseModel):
    id: str = Field(description="the norm and what triggered it; stable across replays")
    norm: str
    kind: str = Field(description="obligation or prohibition")
    text: str = Field(description="the norm as the spec writes it")
    source: str
    bindings: dict[str, str]
    holders: list[str]
    trigger_seq: int | None
    trigger: str = Field(description="what triggered it, with the bound agents")
    created_at: float
    deadline: float | None
    deadline_text: str
    status: str = Field(description="active, fulfilled or violated at t")
    sentence: str = Field("", description="who must do what by when, in words with the bound agents")
    aims: list[str] = Field(description="what it asks, with the bound agents")
    missing: list[OwedAct] = Field(description="the aims not done by t")
    closing_seq: int | None = None
    fulfilled_at: float | None = None
    violated_at: float | None = None
    violated_by: int | None = Field(None, description="the event that made the aim impossible, or the forbidden act")
    late_fulfilment_at: float | None = None
    remaining: float | None = Field(None, description="seconds to the deadline, while active")


class Obligations(BaseModel):
    active: list[Obligation]
    violated: list[Obligation]
    fulfilled: list[Obligation]


class Conjunct(BaseModel):
    text: str
    done_at: float | None


class Landmark(BaseModel):
    id: str
    label: str
    status: str = Field(description="pending, reached or out of order")
    reached_at: float | None
    conjuncts: list[Conjunct]
    unobservable: list[str]


class Scene(BaseModel):
    id: int
    scene: str
    bindings: dict[str, str]
    started_at: float
    status: str = Field(description="in progress, complete, or incomplete (begun again before it was complete)")
    completed_at: float | None
    out_of_order: bool
    follows: int | None
    landmarks: list[Landmark]


class Penalty(BaseModel):
    robot: str
    penalty: str
    applied_at: float
    ends_at: float | None
    ended_at: float | None
    warned_at: float | None
    active: bool
    remaining: float | None


class RobotState(BaseModel):
    role: str | None
    state: str
    penalty: str | None = None
    remaining: float | None = Field(None, description="seconds left of a timed penalty")
    cautions: int = Field(0, description="cautions (yellow cards) in force; a second one sends the robot off")
    warnings: int = Field(0, description="warnings (the HSL's GameController of April 2026)")
    conditions: dict[str, float] = Field(
        default_factory=dict,
        description="timed robot conditions running at t (fall, hold-ball): seconds since each began",
    )


class Decision(BaseModel):
    seq: int
    t: float
    robot: str | None
    violation: str | None
    penalty: str | None
    by: str


class Request(BaseModel):
    seq: int
    t: float
    by: str
    request: str
    decision: str | None
    decided_at: float | None
    applied_at: float | None


class Alert(BaseModel):
    kind: str
    robot: str | None = None
    since: float
    message: str


class Counts(BaseModel):
    obligations_active: int
    obligations_violated: int
    obligations_fulfilled: int
    scenes_in_progress: int
    scenes_incomplete: int
    scenes_complete: int


MISSED_SHOWN = 5  # a console shows its agent's newest violations, not the whole match's


class MatchState(BaseModel):
    t: float
    last_seq: int = Field(description="the newest event (by seq) among those up to t")
    clock: Clock
    score: dict[str, int]
    robots: dict[str, RobotState]
    contracts: dict[str, str] = Field(description="agent -> role in force at t")
    penalties: list[Penalty]
    decisions: list[Decision]
    requests: list[Request]
    scenes: list[Scene]
    counts: Counts
    obligations: Obligations
    violations: list[Obligation]
    alerts: list[Alert]

    def owed_by(self, agent: str) -> list[Obligation]:
        return [o for o in self.obligations.active if agent in o.holders]

    def missed_by(self, agent: str, shown: int = MISSED_SHOWN) -> list[Obligation]:
        """The agent's newest violations, the newest first: what a console tells its holder they missed."""
        return list(reversed([o for o in self.violations if agent in o.holders][-shown:]))

    def owed_acts(self, act: str) -> list[Obligation]:
        """The active obligations that still ask for `act`, whoever holds them."""
        return [o for o in self.obligations.active if any(m.act == act for m in o.missing)]
