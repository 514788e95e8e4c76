"""The SPL GameController status-message CSV (RoboCup 2023, B-Human vs HTWK Robots) into a match's poses.

Each row is one status message a robot sent; `secsremaining` is the only time stamp (1 s): the messages of one
second are spread evenly inside it. Positions stay in each robot's own-team frame (origin at the centre, +x
towards the goal the team attacks), which is Touchline's frame too. The home team's robots are b<jersey>, the
other team's o<jersey>.

The messages also carry the GameController's game state as one flag, `playing`; `game_states` reads from it the
state changes that the flag and the clock together tell, and `import_file` records them as the GameController
bridge records a packet's, as acts of the GC-op.
"""

from __future__ import annotations

import csv
import statistics
from collections import Counter
from collections.abc import Callable, Iterator
from dataclasses import dataclass, replace
from itertools import groupby
from pathlib import Path

from webapp.ingest.checks import FieldBounds, Refused, bounded, finite, player_number
from webapp.models import Match, MatchCreate, PoseCreate

TRUE = {"true", "True", "TRUE", "1"}


@dataclass(frozen=True)
class StatusRow:
    playing: bool
    player: int
    team: int
    fallen: bool
    x: float
    y: float
    theta: float
    ball_age: float
    ball_x: float
    ball_y: float
    secs_remaining: int
    line: int = 0  # where it stands in its file (1 is the header)


HALF_SECONDS = 600  # the half the messages' clock counts down (secsRemaining)
CLOCK_MIN = -32768  # secsRemaining is an int16: GameController 3's half clock overflows below 0 until the half is
# finished by hand (timer.rs: behaviorAtZero overflow), so any value down to the type's least is a time of the half
COLUMNS = ("playing", "player", "team", "fallen", "x", "y", "theta", "ballage", "ballx", "bally", "secsremaining")


def read(path: Path) -> list[StatusRow]:
    """The rows of a status-message CSV (gzip-compressed when its name ends in .gz, and bounded in what it may
    expand to); a file without the columns, without a row, or with a row that is no status message (a number
    that is not finite, a player number no GameController sends) is refused (Refused, a ValueError) with the line
    and what is wrong. `check` then holds the rows against a rule set's field and match."""
    try:
        with bounded(path) as f:
            reader = csv.DictReader(f)
            missing = [c for c in COLUMNS if c not in (reader.fieldnames or ())]
            if missing:
                raise Refused(f"it has no column {', '.join(missing)}")
            rows = []
            for line, r in enumerate(reader, 2):  # line 1 is the header
                try:
                    rows.append(_row(r, line))
                except Refused:
                    raise
                except (TypeError, ValueError) as exc:  # a short row reads None, a bad number raises
                    raise Refused(f"line {line}: {exc}") from None
    except UnicodeDecodeError as exc:
        raise Refused(f"it is not text ({exc.reason} at byte {exc.start})") from None
    except (csv.Error, EOFError, OSError) as exc:  # a broken gzip stream, a NUL in a field, ...
        raise Refused(f"it cannot be read as CSV: {exc}") from None
    if not rows:
        raise Refused("it has no status message")
    return rows


def _row(r: dict, line: int) -> StatusRow:
    where = f"line {line}"
    secs = int(r["secsremaining"])
    if secs < CLOCK_MIN:
        raise Refused(f"{where}: secsremaining {secs} is below what the GameController sends ({CLOCK_MIN})")
    if secs > HALF_SECONDS:
        raise Refused(
            f"{where}: secsremaining {secs} is more than a half's {HALF_SECONDS} s: extra time, which the status "
            "messages cannot place on the match clock (the GameController's log can)"
        )
    row = StatusRow(
        r["playing"] in TRUE,
        int(r["player"]),
        int(r["team"]),
        r["fallen"] in TRUE,
        float(r["x"]),
        float(r["y"]),
        float(r["theta"]),
        float(r["ballage"]),
        float(r["ballx"]),
        float(r["bally"]),
        secs,
        line,
    )
    finite(where, x=row.x, y=row.y, theta=row.theta, ballage=row.ball_age, ballx=row.ball_x, bally=row.ball_y)
    player_number(where, row.player)
    if not 0 <= row.team <= 255:
        raise Refused(f"{where}: team number {row.team} is not an SPL team number (0 to 255)")
    return row


def not_imported(session, match, found: list[PoseCreate]) -> None:
    """Refused when the match holds a pose of the file's robots at the file's times already: the file (or one
    of the same half) was imported into it before."""
    from webapp import store

    if not found:
        return
    agents = sorted({p.agent for p in found})
    clash = store.poses_between(session, match.id, agents, min(p.t for p in found), max(p.t for p in found))
    if clash:
        raise Refused(
            f"match {match.id} has {clash} poses of these robots at this file's times already: it was imported before"
        )


def check(rows: list[StatusRow], society) -> None:
    """The rows against the rule set: each robot on its field or the border strip (Refused names the line)."""
    bounds = FieldBounds.of(society)
    for row in rows:
        bounds.position(f"line {row.line}", row.x, row.y)


def timed(
    rows: list[StatusRow], half_seconds: int = HALF_SECONDS, start: float = 0.0
) -> Iterator[tuple[float, StatusRow]]:
    """Match time for each row: the half's start on the match clock, the second it was sent in (a clock below 0
    goes on past the half's length), plus its place among that second's messages."""
    for secs, group in groupby(rows, key=lambda r: r.secs_remaining):
        batch = list(group)
        base = start + half_seconds - secs
        for i, row in enumerate(batch):
            yield round(base + i / len(batch), 4), row


SOURCE = "status messages"  # the events' source: what they were read from
READY, SET, PLAYING, FINISHED = 1, 2, 3, 4  # the GameController's state codes (RoboCupGameControlData.h)


@dataclass(frozen=True)
class StateChange:
    t: float
    state: int | None  # the GameController's code; None where the messages do not tell it
    why: str


def game_states(
    rows: list[StatusRow], ready_max: float, half_seconds: int = HALF_SECONDS, start: float = 0.0
) -> list[StateChange]:
    """The GameController's state changes that the messages tell, from the turns of the `playing` flag.

    The flag turning true is the switch to PLAYING. Turning false, it is one of two: READY when the clock still
    runs during the stop (a goal or a global game stuck: the GameController leaves PLAYING only for READY while the
    half goes on, and its clock runs in READY and SET once the half has started), FINISHED when the clock has run
    out (at 0 or below: GameController 3's clock overflows until the operator finishes the half). A stop whose
    clock stands with time left (a timeout, a stopped half) tells no state: its change has none.
    The flag reads false in READY and SET alike, so SET is recorded at the latest it can have begun: PLAYING follows
    SET only, and the GameController ends READY by itself after `ready_max` seconds (a record that ends sooner
    tells no SET). Before the first PLAYING the flag tells nothing (the clock stands, so every message is stamped
    in the first second): a match starts in its rules' initial state.
    A file is one half: when it ends in a stop whose clock stands still (`_stands_at_end`), the half was finished
    there, where the clock stopped for good."""
    runs = [
        (playing, list(run)) for playing, run in groupby(timed(rows, half_seconds, start), key=lambda tr: tr[1].playing)
    ]
    changes: list[StateChange] = []
    for index, (playing, run) in enumerate(runs):
        first_t, first = run[0]
        if playing:
            changes.append(StateChange(first_t, PLAYING, "the messages' game state turns to playing"))
            continue
        if index == 0:
            continue
        resumes = runs[index + 1][1][0][0] if index + 1 < len(runs) else None
        if min(r.secs_remaining for _, r in run) < first.secs_remaining:
            changes.append(StateChange(first_t, READY, "play stops and the clock runs on: a goal or a game stuck"))
            set_by = first_t + ready_max
            if resumes is not None or run[-1][0] >= set_by:
                why = "set at the latest: ready ends by itself after its limit, and playing follows set only"
                changes.append(StateChange(set_by if resumes is None else min(set_by, resumes), SET, why))
        elif first.secs_remaining <= 0:
            changes.append(StateChange(first_t, FINISHED, "play stops as the clock runs out"))
            continue
        else:
            changes.append(StateChange(first_t, None, "play stops and the clock stands with time left"))
        if resumes is None and _stands_at_end(rows):
            stopped = start + half_seconds - run[-1][1].secs_remaining  # the start of the clock's last second
            why = "the record ends in a stop with the clock standing still: the half was finished when it stopped"
            changes.append(StateChange(max(stopped, changes[-1].t), FINISHED, why))
    return changes


def _stands_at_end(rows: list[StatusRow]) -> bool:
    """Whether the record's last clock value, in a stop, holds more messages than two seconds of play do (the
    median second of play): the clock stood there, it did not just run out of record."""
    played = Counter(r.secs_remaining for r in rows if r.playing)
    if not played or rows[-1].playing:
        return False
    last = rows[-1].secs_remaining
    tail = 0
    for r in reversed(rows):
        if r.playing or r.secs_remaining != last:
            break
        tail += 1
    return tail > 2 * statistics.median(played.values())


def agent_key(row: StatusRow, home_team: int) -> str:
    return f"{'b' if row.team == home_team else 'o'}{row.player}"


def poses(
    rows: list[StatusRow], home_team: int, half_seconds: int = HALF_SECONDS, start: float = 0.0
) -> list[PoseCreate]:
    return [
        PoseCreate(
            agent=agent_key(r, home_team),
            t=t,
            x=r.x,
            y=r.y,
            theta=r.theta,
            fallen=r.fallen,
            playing=r.playing,
            ball_age=r.ball_age,
            ball_x=r.ball_x,
            ball_y=r.ball_y,
        )
        for t, r in timed(rows, half_seconds, start)
    ]


def score_untold(session, match_id: int, score: dict[str, int]) -> bool:
    """Whether the match's score is not in its record: no goal is recorded, and its game was read from status
    messages, which carry none (so 0 - 0 would be a claim the record cannot make)."""
    from webapp import store

    return not score and SOURCE in store.event_sources(session, match_id)


def add_robots(session, match, rows: list[StatusRow], home_team: int) -> None:
    """The messages' robots as agents of the match, those it lacks."""
    from webapp import store
    from webapp.models import AgentCreate

    have = store.agent_keys(session, match.id)
    jerseys = {agent_key(r, home_team): r.player for r in rows}
    missing = sorted(k for k in jerseys if k not in have)
    if missing:
        store.add_agents(session, match, [AgentCreate(key=k, jersey=jerseys[k]) for k in missing], loc=("csv",))


def state_events(session, match, changes: list[StateChange], source: str = SOURCE) -> tuple[list, list[StateChange]]:
    """The changes as the acts the GameController bridge records for them (the spec's `gamecontroller` table, by
    the agent that enacts its actor then), and the changes left out: those that tell no state, and those when
    nobody enacts the actor."""
    from webapp.contracts.store import timeline
    from webapp.gamecontroller.mapping import mapping_for
    from webapp.models import EventCreate

    mapping = mapping_for(match.rule_set)
    roles = timeline(session, match.id)
    events, left = [], []
    for change in changes:
        operator = roles.holder(mapping.actor, change.t)
        if change.state is None or operator is None:
            left.append(change if operator else replace(change, why=f"{change.why}; nobody enacts {mapping.actor}"))
            continue
        value = mapping.changes["state"].values.get(change.state)
        for act, args in mapping.acts_of("state", {"value": value}):
            events.append(EventCreate(t=change.t, actor=operator, act=act, args=args, source=source))
    return events, left


@dataclass(frozen=True)
class Imported:
    poses: int
    states: int  # the game-state changes recorded
    left: list[StateChange]  # those not recorded (see `state_events`)


OPERATOR_NAME = "GameController operator (as the status messages tell)"


def open_match(session, data: MatchCreate) -> Match:
    """A new match for a file of status messages, with the GameController's operator (`matches.open_match`): the
    game's state changes in the file are that actor's acts, as the bridge records them."""
    from webapp.gamecontroller.matches import open_match as open_gc_match

    return open_gc_match(session, data, OPERATOR_NAME, ("csv",))


def half_start(session, match, half: int) -> float:
    """Where a file's half begins on the match clock: 0 for the first; the second after the first as recorded
    (its last pose or event, which an overflowing first half puts past 600 s), else at the half's length."""
    from webapp import store

    if half == 1:
        return 0.0
    return max(float(HALF_SECONDS), store.latest_time(session, match.id) or 0.0)


def import_into(
    session,
    rows: list[StatusRow],
    match,
    home_team: int,
    opened: bool,
    progress: Callable[[int, int], None] | None = None,
    start: float = 0.0,
) -> Imported:
    """`import_rows` into `match`; a match `open_match` made for the file is then marked as what the file records:
    played, and over."""
    from webapp import store
    from webapp.models import MatchStatus

    done = import_rows(session, rows, match, home_team, progress, start=start)
    if opened:
        for status in (MatchStatus.live, MatchStatus.finished):
            store.change_status(session, match, status)
    return done


def import_file(
    session, path: Path, match, home_team: int, progress: Callable[[int, int], None] | None = None, batch: int = 5000
) -> Imported:
    """Read the file, then `import_rows`."""
    return import_rows(session, read(path), match, home_team, progress, batch)


def import_rows(
    session,
    rows: list[StatusRow],
    match,
    home_team: int,
    progress: Callable[[int, int], None] | None = None,
    batch: int = 5000,
    start: float = 0.0,
) -> Imported:
    """Add the rows' robots as agents (when missing), their game-state changes and their poses. The rows are held
    against the match's rule set and the match's poses first (`check`, `not_imported`): a file refused changes
    nothing. The changes go in one transaction with the first poses."""
    from webapp import store
    from webapp.society.spec import load_society

    check(rows, load_society(match.rule_set))
    found = poses(rows, home_team, start=start)
    not_imported(session, match, found)
    add_robots(session, match, rows, home_team)
    changes = game_states(rows, load_society(match.rule_set).parameters["kickoffReadyMax"].seconds, start=start)
    events, left = state_events(session, match, changes)
    if events:
        store.append_events(session, match.id, events, loc=("csv", "playing"))
    for start in range(0, len(found), batch):
        store.add_poses(session, match.id, found[start : start + batch], loc=("csv",))
        session.commit()
        if progress:
            progress(min(start + batch, len(found)), len(found))
    return Imported(len(found), len(changes) - len(left), left)
