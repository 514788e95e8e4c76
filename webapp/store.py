"""The event store: matches, agents, append-only events with a per-match seq, poses, idempotent writes."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from operator import itemgetter
from typing import Any

import orjson
from sqlalchemy import delete, event, func, update
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session as OrmSession
from sqlmodel import Session, SQLModel, col, select

from webapp.agents import in_order
from webapp.db import database_key
from webapp.errors import InputError, NotFound
from webapp.models import (
    MATCH_TRANSITIONS,
    MAX_ARGS_BYTES,
    Agent,
    AgentCreate,
    Event,
    EventCreate,
    IdempotencyRecord,
    Match,
    MatchCreate,
    MatchStatus,
    Pose,
    PoseCreate,
    utcnow,
)
from webapp.society import rule_set_names, vocabulary
from webapp.society.spec import load_society

IDEMPOTENCY_HEADER = "Idempotency-Key"


def get_match(session: Session, match_id: int) -> Match:
    match = session.get(Match, match_id)
    if match is None:
        raise NotFound(f"match {match_id}")
    return match


def create_match(session: Session, data: MatchCreate) -> Match:
    names = rule_set_names()
    if data.rule_set not in names:
        raise InputError.at(
            ["body", "rule_set"], f"unknown rule set '{data.rule_set}'; known: {', '.join(names)}", "unknown_rule_set"
        )
    match = Match.model_validate(data)
    session.add(match)
    session.commit()
    session.refresh(match)
    return match


def change_status(
    session: Session, match: Match, status: MatchStatus, loc: Sequence[str | int] = ("body", "status")
) -> Match:
    """Start, pause, resume or finish a match; anything else is refused with the statuses it may go to."""
    allowed = MATCH_TRANSITIONS[match.status]
    if status is not match.status and status not in allowed:
        options = " or ".join(s.value for s in allowed) or "nothing: it is over"
        raise InputError.at(
            loc,
            f"the match is {match.status.value}: it can become {options}, not {status.value}",
            "status_change",
            status_code=409,
        )
    match.status = status
    session.add(match)
    session.commit()
    session.refresh(match)
    return match


def fed_match(session: Session, match_id: int | None) -> Match | None:
    """The match a field-network listener feeds: the configured one, else the newest live match."""
    if match_id is not None:
        return session.get(Match, match_id)
    return session.exec(select(Match).where(Match.status == MatchStatus.live).order_by(col(Match.id).desc())).first()


def list_matches(session: Session, limit: int = 200) -> Sequence[Match]:
    return session.exec(select(Match).order_by(col(Match.id).desc()).limit(limit)).all()


def agent_keys(session: Session, match_id: int) -> set[str]:
    """The agent keys of a match, read from the store (not the cache)."""
    return set(session.exec(select(Agent.key).where(Agent.match_id == match_id)).all())


def list_agents(session: Session, match_id: int) -> Sequence[Agent]:
    return session.exec(select(Agent).where(Agent.match_id == match_id).order_by(col(Agent.id))).all()


def add_agents(
    session: Session, match: Match, agents: Sequence[AgentCreate], loc: Sequence[str | int], commit: bool = True
) -> list[Agent]:
    """Add agents to a match; `commit=False` leaves them in the caller's transaction (an import that commits, or
    rolls back, everything it read at once)."""
    taken = agent_keys(session, match.id)
    seen: set[str] = set()
    for i, agent in enumerate(agents):
        if agent.key in taken or agent.key in seen:
            raise InputError.at([*loc, i, "key"], f"agent {agent.key} already exists in this match", "duplicate")
        seen.add(agent.key)
    rows = [Agent(match_id=match.id, **a.model_dump()) for a in agents]
    session.add_all(rows)
    if commit:
        session.commit()
        for row in rows:
            session.refresh(row)
    else:
        session.flush()  # in the caller's transaction; a caller that rolls it back calls forget_agents
    known = _known_agents.get((database_key(session), match.id))
    if known is not None:  # the cache answers "known" for the new agents at once (an act may name one next)
        known.update({row.key: row.kind.value if hasattr(row.kind, "value") else str(row.kind) for row in rows})
    return rows


def forget_agents(session: Session, match_id: int) -> None:
    """Drop what the cache knows of a match's agents (after a rollback of agents added without a commit)."""
    _known_agents.pop((database_key(session), match_id), None)


def discard_match(session: Session, match_id: int) -> None:
    """Remove a match an import made and then refused, with every row that names it: a refused import leaves
    nothing behind. Only for a match nobody else has seen (it was never live, nothing was recorded by hand)."""
    for table in reversed(SQLModel.metadata.sorted_tables):
        if table.name != "match" and "match_id" in table.c:
            session.execute(delete(table).where(table.c.match_id == match_id))
    session.execute(delete(Match).where(col(Match.id) == match_id))
    session.commit()
    forget_agents(session, match_id)


def _unknown_actor(key: str, known: set[str]) -> str:
    listed = ", ".join(in_order(known)) or "none yet"
    return f"unknown agent '{key}': this match's agents are {listed}"


# Agents are never removed, so an agent once seen stays valid: the cache only answers "known", and a miss
# asks the store again (another process may have added the agent).
_known_agents: dict[tuple[str, int], dict[str, str]] = {}


def agent_kinds(session: Session, match_id: int, keys: Sequence[str] = ()) -> dict[str, str]:
    """The match's agents and their kinds (robot or human), from the cache when it knows every key asked."""
    cache_key = (database_key(session), match_id)
    known = _known_agents.get(cache_key)
    if known is None or not set(keys) <= known.keys():
        rows = session.exec(select(Agent.key, Agent.kind).where(Agent.match_id == match_id)).all()
        known = {k: (kind.value if hasattr(kind, "value") else str(kind)) for k, kind in rows}
        _known_agents[cache_key] = known
    return known


# A match's rule set is fixed when the match is created (no route changes it) and matches are never removed, so
# once read it is kept: a robot's pose batch then costs no query for it. A rollback forgets them all: a match
# created in the rolled-back transaction is gone, and its id may be given to the next one.
_rule_sets: dict[tuple[str, int], str] = {}


@event.listens_for(OrmSession, "after_rollback")
def _forget_rule_sets(_session) -> None:
    _rule_sets.clear()


def rule_set_of(session: Session, match_id: int) -> str:
    """A match's rule set, read alone (loading the whole row costs more than a batch's checks)."""
    cache_key = (database_key(session), match_id)
    known = _rule_sets.get(cache_key)
    if known is not None:
        return known
    found = session.exec(select(Match.rule_set).where(Match.id == match_id)).first()
    if found is None:
        raise NotFound(f"match {match_id}")
    _rule_sets[cache_key] = found
    return found


def check_agents(
    session: Session, match_id: int, keys: Sequence[str], loc: Sequence[str | int], field: str
) -> dict[str, str]:
    known = agent_kinds(session, match_id, keys)
    if not known:
        get_match(session, match_id)  # an unknown match is a 404, not an unknown agent
    for i, key in enumerate(keys):
        if key not in known:
            raise InputError.at([*loc, i, field], _unknown_actor(key, set(known)), "unknown_agent")
    return known


def lock_match(session: Session, match_id: int) -> None:
    """Take the match's write lock for a check-then-write (a no-op UPDATE: SQLite's write lock, PostgreSQL's
    row lock), so two concurrent writers cannot both pass a check that only one of them may pass."""
    found = (
        session.connection()
        .execute(
            update(Match).where(col(Match.id) == match_id).values(last_seq=Match.last_seq).returning(col(Match.id))
        )
        .scalar_one_or_none()
    )
    if found is None:
        session.rollback()
        raise NotFound(f"match {match_id}")


def _reserve_seqs(session: Session, match_id: int, count: int) -> tuple[int, str]:
    """Reserve `count` seqs atomically; answer the first and the match's rule set. The UPDATE also takes
    SQLite's write lock, so the checks that follow see no concurrent writer."""
    row = (
        session.connection()
        .execute(
            update(Match)
            .where(col(Match.id) == match_id)
            .values(last_seq=col(Match.last_seq) + count)
            .returning(col(Match.last_seq), col(Match.rule_set))
        )
        .first()
    )
    if row is None:
        session.rollback()
        raise NotFound(f"match {match_id}")
    return row[0] - count + 1, row[1]


def _finite(value: Any) -> bool:
    if isinstance(value, float):
        return math.isfinite(value)
    if isinstance(value, dict):
        return all(_finite(v) for v in value.values())
    if isinstance(value, (list, tuple)):
        return all(_finite(v) for v in value)
    return True


def _json(args: dict) -> str:
    # orjson: several times faster than the json module on a batch's hundreds of small dicts
    return orjson.dumps(args, default=str, option=orjson.OPT_NON_STR_KEYS).decode()


def _encoded_args(args: dict, loc) -> tuple[str, dict | None]:
    """The args as the JSON text stored, or the problem: JSON has no NaN, and args take at most MAX_ARGS_BYTES."""
    if not _finite(args):
        return "", {"loc": list(loc), "type": "not_json", "msg": "args hold no NaN or infinity (JSON has none)"}
    text = _json(args)
    size = len(text.encode())
    if size > MAX_ARGS_BYTES:
        why = f"args take at most {MAX_ARGS_BYTES} bytes of JSON; these take {size}"
        return "", {"loc": list(loc), "type": "too_large", "msg": why}
    return text, None


def _memo_key(act: str, args: dict) -> tuple | None:
    """An event's act and args as a key, where they are flat (a batch repeats its acts: each is checked once)."""
    if all(isinstance(v, (str, int, bool)) or v is None for v in args.values()):
        return (act, *((k, type(v), v) for k, v in args.items()))  # the type too: True == 1, but not in JSON
    return None


def append_events(
    session: Session, match_id: int, events: Sequence[EventCreate], loc=("body", "events"), own_endpoint: bool = False
) -> list[dict]:
    """Append a batch, all or nothing; answer the stored events (as EventPublic's JSON) with their seq.

    Each act is checked against the rule set's vocabulary. The caller commits (through `idempotent`, or itself)."""
    first, rule_set = _reserve_seqs(session, match_id, len(events))
    try:
        kinds = check_agents(session, match_id, [ev.actor for ev in events], loc, "actor")
        society = load_society(rule_set)
        problems: list[dict] = []
        filled_args: list[dict] = []
        encoded: list[str] = []
        checked: dict[tuple, tuple[dict, str]] = {}  # the acts of this batch that passed, with their args
        for i, ev in enumerate(events):
            if ev.t > society.match_time_limit:
                problems.append(_beyond_the_match(society, ev.t, (*loc, i, "t")))
            if ev.corrects_seq is not None and ev.corrects_seq >= first + i:
                problems.append(
                    {
                        "loc": [*loc, i, "corrects_seq"],
                        "type": "value_error",
                        "msg": f"event {ev.corrects_seq} does not exist yet: a correction names an earlier event",
                    }
                )
            key = _memo_key(ev.act, ev.args)
            passed = checked.get(key) if key is not None else None
            if passed is not None:
                filled_args.append(passed[0])
                encoded.append(passed[1])
                continue
            text, problem = _encoded_args(ev.args, (*loc, i, "args"))
            if problem is not None:
                problems.append(problem)
                continue
            found, filled = vocabulary.check_event(society, ev.act, ev.args, kinds, (*loc, i))
            if own_endpoint:
                found = [p for p in found if p["type"] != "own_endpoint"]
            problems += found
            filled_args.append(filled)
            encoded.append(text if filled == ev.args else _json(filled))
            if key is not None and not found:
                checked[key] = (filled, encoded[-1])
        if problems:
            raise InputError(problems)
    except InputError:
        session.rollback()
        raise
    recorded_at = utcnow()
    stored: list[dict[str, Any]] = [
        {
            "seq": first + i,
            "t": ev.t,
            "actor": ev.actor,
            "act": ev.act,
            "args": encoded[i],
            "source": ev.source,
            "corrects_seq": ev.corrects_seq,
        }
        for i, ev in enumerate(events)
    ]
    try:
        _event_insert.run(session.connection(), stored, {"match_id": match_id, "recorded_at": recorded_at})
    except IntegrityError:
        session.rollback()
        _known_agents.clear()
        raise InputError.at(list(loc), "an actor is not an agent of this match", "unknown_agent") from None
    stamp = recorded_at.isoformat()
    for row, args in zip(stored, filled_args, strict=True):  # the answer: each stored row with its args as JSON
        row["args"], row["recorded_at"] = args, stamp
    return stored


def list_events(
    session: Session,
    match_id: int,
    after_seq: int = 0,
    limit: int = 100,
    before_seq: int | None = None,
    newest_first=False,
) -> Sequence[Event]:
    query = select(Event).where(Event.match_id == match_id, Event.seq > after_seq)
    if before_seq is not None:
        query = query.where(Event.seq < before_seq)
    order = col(Event.seq).desc() if newest_first else col(Event.seq)
    return session.exec(query.order_by(order).limit(limit)).all()


class DriverInsert:
    """A table's INSERT written once per dialect and set of shared columns, and run through the driver's own
    executemany: in a batch of hundreds of rows, the ORM's per-row parameter work costs more than the database
    does. The columns are the table's own (its model declares them once), the shared ones last, so a row's
    parameters are its own values picked in order and the shared ones appended; rows give plain values, already
    encoded where the column needs it (JSON as text)."""

    def __init__(self, table, processed: tuple[str, ...] = ()):
        self.table = table
        self.columns = tuple(c.name for c in table.columns if not c.primary_key)
        self.processed = processed  # columns whose type turns the value into what the driver takes (datetimes)
        self._written: dict[tuple[str, tuple[str, ...]], tuple[str, Callable, dict]] = {}

    def _for(self, dialect, shared: tuple[str, ...]) -> tuple[str, Callable, dict]:
        key = (dialect.name, shared)
        if key not in self._written:
            own = tuple(c for c in self.columns if c not in shared)
            quote = dialect.identifier_preparer
            mark = "?" if dialect.paramstyle == "qmark" else "%s"
            sql = (
                f"INSERT INTO {quote.format_table(self.table)} ({', '.join(quote.quote(c) for c in own + shared)}) "
                f"VALUES ({', '.join([mark] * (len(own) + len(shared)))})"
            )
            pick = itemgetter(*own) if len(own) > 1 else (lambda row, c=own[0]: (row[c],))
            processors = {c: self.table.c[c].type.dialect_impl(dialect).bind_processor(dialect) for c in self.processed}
            self._written[key] = (sql, pick, {c: f for c, f in processors.items() if f})
        return self._written[key]

    def run(self, connection, rows: Sequence[Mapping[str, Any]], same: Mapping[str, Any]) -> None:
        """Insert `rows`; `same` holds the values every row shares (the match, the time of recording)."""
        sql, pick, processors = self._for(connection.dialect, tuple(same))
        shared = tuple(processors[c](v) if c in processors else v for c, v in same.items())
        connection.exec_driver_sql(sql, [pick(row) + shared for row in rows])


_event_insert = DriverInsert(Event.__table__, processed=("recorded_at",))  # type: ignore[attr-defined]
_pose_insert = DriverInsert(Pose.__table__)  # type: ignore[attr-defined]


def _beyond_the_match(society, t: float, loc) -> dict:
    return {
        "loc": list(loc),
        "type": "beyond_the_match",
        "msg": (
            f"{t:g} s is past the end of any match under rule set {society.rule_set} "
            f"({society.match_time_limit:g} s: "
            "two halves, the break, overtime, a shoot-out and a timeout each)"
        ),
    }


def add_poses(
    session: Session,
    match_id: int,
    poses: Sequence[PoseCreate] | Sequence[Mapping[str, Any]],
    loc=("body", "poses"),
    bounded: bool = True,
) -> int:
    """Store a batch of robot poses: models, or dicts with every field (as the API's body parser gives them).
    `bounded`: within the rule set's match time (imports of other sports' tracking data, longer than an SPL match,
    pass False)."""
    rows: list[Mapping[str, Any]] = [p.__dict__ if isinstance(p, PoseCreate) else p for p in poses]
    agents = [r["agent"] for r in rows]
    ts = [r["t"] for r in rows]
    kinds = check_agents(session, match_id, agents, loc, "agent")
    if bounded:
        society = load_society(rule_set_of(session, match_id))
        if max(ts) > society.match_time_limit:
            i = next(i for i, t in enumerate(ts) if t > society.match_time_limit)
            raise InputError([_beyond_the_match(society, ts[i], (*loc, i, "t"))])
    seen: dict[tuple[str, float], int] = {}
    for i, key in enumerate(zip(agents, ts, strict=True)):
        agent, t = key
        if kinds[agent] != "robot":
            raise InputError.at(
                [*loc, i, "agent"], f"{agent} is a {kinds[agent]}: poses are the robots' positions", "not_a_robot"
            )
        if key in seen:
            raise InputError.at(
                [*loc, i, "t"],
                f"agent {agent} has two poses at t={t} in this batch (also item {seen[key]})",
                "duplicate",
            )
        seen[key] = i
    try:
        _pose_insert.run(session.connection(), rows, {"match_id": match_id})
    except IntegrityError:
        session.rollback()
        raise _pose_conflict(session, match_id, agents, ts, loc) from None
    return len(rows)


def _pose_conflict(session: Session, match_id: int, agents: list[str], ts: list[float], loc) -> InputError:
    stored = set(
        session.exec(
            select(Pose.agent, Pose.t).where(Pose.match_id == match_id, Pose.t >= min(ts), Pose.t <= max(ts))
        ).all()
    )
    for i, key in enumerate(zip(agents, ts, strict=True)):
        if key in stored:
            return InputError.at([*loc, i, "t"], f"agent {key[0]} already has a pose at t={key[1]}", "duplicate")
    return InputError.at(list(loc), "the poses conflict with stored rows", "conflict", status_code=409)


def list_poses(
    session: Session, match_id: int, agent: str | None, t0: float | None, t1: float | None, limit: int
) -> Sequence[Pose]:
    query = select(Pose).where(Pose.match_id == match_id)
    if agent is not None:
        query = query.where(Pose.agent == agent)
    if t0 is not None:
        query = query.where(Pose.t >= t0)
    if t1 is not None:
        query = query.where(Pose.t <= t1)
    return session.exec(query.order_by(col(Pose.t), col(Pose.agent)).limit(limit)).all()


def newest_pose_time(session: Session, match_id: int, at: float | None = None) -> float | None:
    """The match time of the match's newest pose (at or before `at`, when given); None when there is none."""
    query = select(func.max(Pose.t)).where(Pose.match_id == match_id)
    if at is not None:
        query = query.where(Pose.t <= at)
    return session.exec(query).one()


def latest_time(session: Session, match_id: int) -> float | None:
    """The latest match time the match records, of a pose or an event (None: it records neither)."""
    pose = newest_pose_time(session, match_id)
    event = session.exec(select(func.max(Event.t)).where(Event.match_id == match_id)).one()
    times = [float(t) for t in (pose, event) if t is not None]
    return max(times) if times else None


def poses_between(session: Session, match_id: int, agents: Sequence[str], t0: float, t1: float) -> int:
    """How many poses of these agents the match holds from t0 to t1."""
    return session.exec(
        select(func.count())
        .select_from(Pose)
        .where(Pose.match_id == match_id, col(Pose.agent).in_(list(agents)), Pose.t >= t0, Pose.t <= t1)
    ).one()


def corrected_events(session: Session, match_id: int, seqs: list[int]) -> dict[int, tuple[str, str, float, str]]:
    """The events that corrections name, by seq: (actor, act, t, source), for the right to correct them."""
    rows = session.exec(select(Event).where(Event.match_id == match_id, col(Event.seq).in_(sorted(set(seqs))))).all()
    return {e.seq: (e.actor, e.act, e.t, e.source) for e in rows}


def event_sources(session: Session, match_id: int) -> set[str]:
    """What the match's events were recorded from (api, gamecontroller, status messages, ...)."""
    return set(session.exec(select(Event.source).where(Event.match_id == match_id).distinct()).all())


def count_rows(session: Session, table, match_id: int) -> int:
    return session.exec(select(func.count()).select_from(table).where(table.match_id == match_id)).one()


def idempotent(
    session: Session,
    match_id: int,
    scope: str,
    key: str | None,
    payload_hash: str,
    produce: Callable[[], tuple[int, Any]],
) -> tuple[int, Any]:
    """Run a write once per (match, scope, key): a retry with the same key and body gets the first answer."""
    if key is None:
        status, body = produce()
        session.commit()
        return status, body
    if not key or len(key) > 200 or not key.isprintable():
        raise InputError.at(["header", IDEMPOTENCY_HEADER], "must be 1 to 200 printable characters")
    stored = _stored_answer(session, match_id, scope, key, payload_hash)
    if stored is not None:
        return stored
    status, body = produce()
    session.add(
        IdempotencyRecord(
            match_id=match_id, scope=scope, key=key, request_hash=payload_hash, status_code=status, response=body
        )
    )
    try:
        session.commit()
    except IntegrityError:
        # Another request with the same key won the race: its writes stand, ours are rolled back.
        session.rollback()
        stored = _stored_answer(session, match_id, scope, key, payload_hash)
        if stored is None:
            raise
        return stored
    return status, body


def _stored_answer(session: Session, match_id: int, scope: str, key: str, payload_hash: str) -> tuple[int, Any] | None:
    record = session.exec(
        select(IdempotencyRecord).where(
            IdempotencyRecord.match_id == match_id, IdempotencyRecord.scope == scope, IdempotencyRecord.key == key
        )
    ).first()
    if record is None:
        return None
    if record.request_hash != payload_hash:
        raise InputError.at(
            ["header", IDEMPOTENCY_HEADER],
            "this key was already used for a different request body; use a new key for new data",
            "idempotency_key_reused",
        )
    return record.status_code, record.response
