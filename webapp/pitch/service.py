"""The viser server of the dashboard: started and stopped with the app, one scene per connected viewer.

Each viewer chooses a match and a time; the scene replays it (play and pause, 1x to 16x) or follows it live,
at up to 30 Hz. The share button is hidden: it would open a tunnel to an outside service. The viser server
listens on the loopback only (TOUCHLINE_VIEWER_PORT); browsers reach it through the app's /viewer relay.
"""

from __future__ import annotations

import hmac
import logging
import secrets
import threading
import time
from collections import OrderedDict
from typing import Any, Literal, overload

import numpy as np
from sqlalchemy import func
from sqlmodel import Session, col, select

from webapp.db import database_key
from webapp.errors import NotFound
from webapp.models import Match, MatchStatus, Pose
from webapp.pitch.scene import PitchScene, behaviour_colour
from webapp.recognition.online import beliefs, newest_model
from webapp.society.spec import load_society

log = logging.getLogger("touchline.pitch")
SPEEDS = {"1x": 1.0, "2x": 2.0, "4x": 4.0, "8x": 8.0, "16x": 16.0}
FRAME_S = 1 / 30
RELAY_HEADER = "X-Touchline-Relay"
MAX_RECORDING_FRAMES = 20_000  # an hour at 5 frames a second: the longest SPL match, with overtime and a shoot-out


class Penalized:
    """Whether a robot is penalized at t, from the monitor's penalties (the referees' and the GameController's);
    the scene then draws it at the sideline, as the GameController's own monitors do."""

    def __init__(self, engine, match):
        from webapp.monitor.live import monitors

        with Session(engine) as session:
            penalties = monitors.get(session, match).state(limit=5000).penalties
        self.intervals: dict[str, list[tuple[float, float]]] = {}
        for p in penalties:
            end = p.ended_at if p.ended_at is not None else (p.ends_at if p.ends_at is not None else float("inf"))
            self.intervals.setdefault(p.robot, []).append((p.applied_at, end))

    def __call__(self, agent: str, t: float) -> bool:
        return any(start <= t < end for start, end in self.intervals.get(agent, ()))


class Viewer:
    """One connected client: its match, its time, its playback."""

    def __init__(self, service: PitchService, client):
        self.service, self.client = service, client
        self.scene: PitchScene | None = None
        self.end = 0.0
        self.stop = threading.Event()
        matches = service.matches_with_poses()
        labels = [f"{m.id}: {m.name}" for m in matches] or ["no match with poses"]
        gui = client.gui
        self.match = gui.add_dropdown("Match", options=labels, initial_value=labels[0])
        self.t = gui.add_slider("Match time (s)", min=0.0, max=1.0, step=0.1, initial_value=0.0)
        self.playing = gui.add_checkbox("Play", initial_value=False)
        self.live = gui.add_checkbox("Live", initial_value=False)
        self.speed = gui.add_dropdown("Speed", options=list(SPEEDS), initial_value="1x")
        self.recognise = gui.add_checkbox("Recognised behaviours", initial_value=True)
        self.robot = gui.add_dropdown("Robot's beliefs", options=["none"], initial_value="none")
        self.game_text = gui.add_markdown("")
        self.belief_text = gui.add_markdown("")
        self.monitor: Any = None
        self.beliefs_t: float | None = None
        self.match_id = 0
        self.history: list[tuple[float, dict[str, float]]] = []
        self.history_of = "none"
        self.plot: Any = None
        self.marker_folder: Any = None
        self.penalties_seq: int | None = None
        self.match.on_update(lambda _: self.load())
        self.t.on_update(lambda _: self.scene and self._frame(self.t.value))
        self.recognise.on_update(lambda _: self._behaviours(self.t.value, force=True))
        self.robot.on_update(lambda _: self._behaviours(self.t.value, force=True))
        self.thread = threading.Thread(target=self._play, daemon=True)
        self.load()
        self.thread.start()

    def load(self) -> None:
        value = self.match.value
        if not value[:1].isdigit():
            return
        match_id = int(value.split(":", 1)[0])
        with Session(self.service.engine) as session:
            match = session.get(Match, match_id)
            poses = session.exec(select(Pose).where(Pose.match_id == match_id)).all()
        if match is None:  # removed since the list was made
            return
        params = {n: p.value for n, p in load_society(match.rule_set).parameters.items()}
        self.client.scene.reset()
        self.match_id = match_id
        self.scene = PitchScene(self.client, params, poses, Penalized(self.service.engine, match))
        self.monitor = self._monitor(match)
        self.end = max((p.t for p in poses), default=0.0)
        self.t.max = max(self.end, 1.0)
        agents = sorted({p.agent for p in poses})
        self.robot.options = ["none", *agents]
        self.robot.value = "none"
        self.beliefs_t = None
        self.t.value = 0.0
        self._frame(0.0)
        self._markers(match)

    def _frame(self, t: float) -> None:
        self._behaviours(t)
        if self.monitor is not None:
            text = game_markdown(self.monitor.clock_at(t))
            if text != self.game_text.content:  # a message only when the second shown changes
                self.game_text.content = text
        if self.scene is not None:
            self.scene.show(t)

    def _monitor(self, match):
        from webapp.monitor.live import monitors

        with Session(self.service.engine) as session:
            return monitors.get(session, match)

    def _behaviours(self, t: float, force: bool = False) -> None:
        """The coach's view: each robot's recognised behaviour, refreshed once per match second (and on a jump)."""
        if self.scene is None or (not force and self.beliefs_t is not None and 0 <= t - self.beliefs_t < 1.0):
            return
        self.beliefs_t = t
        if not self.recognise.value:
            self.scene.behaviours = {}
            self.belief_text.content = ""
        else:
            with Session(self.service.engine) as session:
                row = newest_model(session)
                robot_beliefs = {} if row is None else beliefs(session, self.match_id, t, row)
            self.scene.behaviours = behaviour_labels(robot_beliefs)
            self.belief_text.content = belief_markdown(self.robot.value, robot_beliefs, row is not None)
            self._belief_history(t, robot_beliefs.get(self.robot.value))
        if force:
            self.scene.show(t)

    def _belief_history(self, t: float, robot: dict | None) -> None:
        """The chosen robot's beliefs over the last minute of match time, as a plot (a jump starts it afresh)."""
        from viser import uplot

        history = self.history
        if robot is None or (history and (self.robot.value != self.history_of or not 0 < t - history[-1][0] <= 5.0)):
            history = []
        if robot is not None:
            history = [*history, (t, robot["beliefs"])][-60:]
        self.history, self.history_of = history, self.robot.value
        if self.plot is not None:
            self.plot.remove()
            self.plot = None
        if len(history) < 2:
            return
        names = sorted(history[-1][1])
        data = (np.array([h[0] for h in history]), *(np.array([h[1].get(n, 0.0) for h in history]) for n in names))
        series = (
            uplot.Series(label="t (s)"),
            *(uplot.Series(label=n, stroke="rgb({},{},{})".format(*behaviour_colour(n)), width=2) for n in names),
        )
        self.plot = self.client.gui.add_uplot(data, series, title=f"{self.robot.value}: beliefs over time", aspect=2.0)

    def _markers(self, match) -> None:
        """The monitor's landmarks and penalties as buttons that jump to their time."""
        from webapp.monitor.live import monitors

        if self.marker_folder is not None:
            self.marker_folder.remove()
        with Session(self.service.engine) as session:
            state = monitors.get(session, match).state(limit=50)
        marks = [(p.applied_at, f"penalty {p.robot}") for p in state.penalties]
        marks += [(s.completed_at or s.started_at, s.scene) for s in state.scenes]
        self.marker_folder = self.client.gui.add_folder("Markers")
        with self.marker_folder:
            for when, label in sorted(marks)[:40]:
                button = self.client.gui.add_button(f"{when:7.1f} s  {label}")
                button.on_click(lambda _, when=when: setattr(self.t, "value", min(when, self.t.max)))

    def refresh(self) -> None:
        """Live: take in the poses that arrived since, and follow the newest."""
        with Session(self.service.engine) as session:
            newer = session.exec(select(Pose).where(Pose.match_id == self.match_id, Pose.t > self.end)).all()
        with Session(self.service.engine) as session:
            match = session.get(Match, self.match_id)
        if match is None or self.scene is None:
            return
        if match.last_seq != self.penalties_seq:  # new events may start or end penalties, and change the game
            self.scene.penalized_at, self.penalties_seq = Penalized(self.service.engine, match), match.last_seq
            self.monitor = self._monitor(match)
        if newer:
            self.scene.extend(newer)
            self.end = max(p.t for p in newer)
            self.t.max = max(self.end, 1.0)

    def _play(self) -> None:
        last = checked = time.monotonic()
        while not self.stop.is_set():
            now = time.monotonic()
            dt, last = now - last, now
            if self.scene is not None and self.live.value:
                if now - checked > 0.5:
                    self.refresh()
                    checked = now
                self.t.value = self.end
            elif self.scene is not None and self.playing.value and self.t.value < self.end:
                self.t.value = min(self.end, self.t.value + dt * SPEEDS[self.speed.value])
            time.sleep(FRAME_S)


def behaviour_labels(robot_beliefs: dict[str, dict]) -> dict[str, tuple[str, float]]:
    """What the scene shows of each robot's recognition: its behaviour and how sure the recogniser is."""
    return {a: (b["behaviour"], b["confidence"]) for a, b in robot_beliefs.items()}


def game_markdown(clock) -> str:
    """The game at the time shown, as the monitor keeps it: the half, the game's state, the clock (and a set play)."""
    left = int(clock.remaining)  # whole seconds, cut as the GameController's secsRemaining
    text = f"**Half {clock.half}** · {clock.phase} · {left // 60}:{left % 60:02d} left"
    if clock.set_play:
        text += f" · {clock.set_play} ({clock.set_play_team}, {clock.set_play_remaining:.0f} s)"
    if clock.game_phase and clock.game_phase != "normal":
        text += f" · {clock.game_phase}"
    if clock.shootout is not None:
        so = clock.shootout
        text += f" · shoot-out {so.goals.get('home', 0)}–{so.goals.get('away', 0)}"
    return text


def belief_markdown(robot: str, robot_beliefs: dict[str, dict], have_model: bool) -> str:
    if not have_model:
        return "_No recognition model trained yet (Models page)._"
    if robot == "none":
        return ""
    b = robot_beliefs.get(robot)
    if b is None:
        return f"**{robot}**: no recent track at this time."
    rows = "\n".join(
        f"| {k} | {'#' * round(v * 20)} {v:.2f} |" for k, v in sorted(b["beliefs"].items(), key=lambda kv: -kv[1])
    )
    head = f"**{robot}**: {b['behaviour']} ({b['confidence']:.0%}; decided from {b['needs']:.0%})"
    return f"{head}\n\n| behaviour | belief |\n|---|---|\n{rows}"


class PitchService:
    def __init__(self, engine, host: str, port: int):
        import viser

        self.engine = engine
        self.server = viser.ViserServer(host=host, port=port, verbose=False)
        self.server.gui.configure_theme(show_share_button=False)
        self.viewers: dict[int, Viewer] = {}
        self.relay_secret = secrets.token_urlsafe(32)  # known to this process only: the relay sends it upstream
        self.refused: set[int] = set()
        self.server._websock_server.on_client_connect(self._screen)
        self.server.on_client_connect(self._connect)
        self.server.on_client_disconnect(self._disconnect)

    @property
    def port(self) -> int:
        return self.server.get_port()

    def matches_with_poses(self) -> list[Match]:
        with Session(self.engine) as session:
            ids = set(session.exec(select(Pose.match_id).distinct()).all())
            return [m for m in session.exec(select(Match).order_by(col(Match.id).desc())).all() if m.id in ids]

    async def _screen(self, connection_handle) -> None:
        """Every websocket to viser, at its handshake: only the dashboard's /viewer relay (behind the login) knows
        the secret; any other local process or page that found this loopback port is closed before anything of
        a match is sent."""
        # viser's transport keeps each client's websocket by its id, with the handshake it came with
        connection = self.server._websock_server._live_connections.get(connection_handle.client_id)
        headers = connection.request.headers if connection is not None and connection.request is not None else {}
        if hmac.compare_digest(headers.get(RELAY_HEADER, ""), self.relay_secret):
            return
        self.refused.add(connection_handle.client_id)
        log.warning("a viewer connection that did not come through the dashboard was refused")
        if connection is not None:
            await connection.close(4403, "the 3D viewer is reached through the dashboard")

    def _connect(self, client) -> None:
        if client.client_id not in self.refused:
            self._start_viewer(client)

    def _start_viewer(self, client) -> None:
        try:
            self.viewers[client.client_id] = Viewer(self, client)
        except Exception as exc:  # noqa: BLE001  a viewer that fails to load leaves the others and the app running
            log.error("a 3D viewer could not start: %s", exc)

    def _disconnect(self, client) -> None:
        viewer = self.viewers.pop(client.client_id, None)
        if viewer is not None:
            viewer.stop.set()  # an idle viewer's scene and thread are released

    def close(self) -> None:
        for viewer in self.viewers.values():
            viewer.stop.set()
        self.server.stop()


def closed_server(viser):
    """A viser server no websocket may join: a recording's scene is built on it (viser serializes only what a
    server's scene holds) and nobody reads it live. Every connection is closed at its handshake, before any of
    the scene is sent; the recording goes out through the authenticated download alone."""
    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    transport = server._websock_server

    async def refuse(handle) -> None:
        connection = transport._live_connections.get(handle.client_id)
        if connection is not None:
            await connection.close(4403, "a recording is downloaded from the dashboard, not watched here")

    transport.on_client_connect(refuse)
    return server


@overload
def record(engine, match_id: int, fps: float = ..., as_html: Literal[False] = ...) -> bytes: ...
@overload
def record(engine, match_id: int, fps: float = ..., *, as_html: Literal[True]) -> str: ...
def record(engine, match_id: int, fps: float = 5.0, as_html: bool = False) -> bytes | str:
    """A `.viser` recording of a match's poses (viser's scene serializer), or the same as a standalone player page."""
    data, html = record_both(engine, match_id, fps)
    return html if as_html else data


def record_both(engine, match_id: int, fps: float = 5.0) -> tuple[bytes, str]:
    """A match's recording as a `.viser` file and as a standalone player page, from one build of its scene.

    The scene is built on a server of its own (any free port, on the loopback, `closed_server`: no websocket may
    join it), so a recording touches no viewer's scene and nobody watches it being built."""
    import viser

    with Session(engine) as session:
        match = session.get(Match, match_id)
        if match is None:
            raise NotFound(f"match {match_id}")
        poses = session.exec(select(Pose).where(Pose.match_id == match_id)).all()
    params = {n: p.value for n, p in load_society(match.rule_set).parameters.items()}
    server = closed_server(viser)
    try:
        server.gui.configure_theme(show_share_button=False)
        serializer = server.get_scene_serializer()
        scene = PitchScene(server, params, poses, Penalized(engine, match))
        end = max((p.t for p in poses), default=0.0)
        # Bounded whatever the data: a longer match is recorded at fewer frames a second, never more frames.
        fps = min(fps, MAX_RECORDING_FRAMES / max(end, 1.0))
        steps = min(int(end * fps) + 1, MAX_RECORDING_FRAMES)
        for i in range(steps):
            scene.show(i / fps)
            serializer.insert_sleep(1 / fps)
        data = serializer.serialize()
        # viser serializes a scene once; its player page wraps the same bytes, so it is handed those
        serializer.serialize = lambda: data
        return data, serializer.as_html()
    finally:
        server.stop()


KEPT_RECORDINGS = 8  # recordings kept built, the newest asked for: a few matches reviewed at once


class Recordings:
    """Each match's recording built once per version of the match (its events and its poses), not per download:
    a second download of an unchanged match is served as built, a new event or pose makes the next one anew."""

    def __init__(self, kept: int = KEPT_RECORDINGS):
        self.kept = kept
        self._built: OrderedDict[tuple, tuple[bytes, str]] = OrderedDict()
        self._lock = threading.Lock()
        self._building: dict[tuple, threading.Lock] = {}
        self.builds = 0

    @staticmethod
    def version(engine, match_id: int) -> tuple:
        with Session(engine) as session:
            match = session.get(Match, match_id)
            if match is None:
                raise NotFound(f"match {match_id}")
            count, newest = session.exec(
                select(func.count(col(Pose.id)), func.max(col(Pose.id))).where(Pose.match_id == match_id)
            ).one()
            return (database_key(session), match_id, match.rule_set, match.last_seq, count, newest)

    def get(self, engine, match_id: int, as_html: bool = False) -> bytes | str:
        data, html = self.both(engine, match_id)
        return html if as_html else data

    def both(self, engine, match_id: int) -> tuple[bytes, str]:
        key = self.version(engine, match_id)
        with self._lock:
            if key in self._built:
                self._built.move_to_end(key)
                return self._built[key]
            building = self._building.setdefault(key, threading.Lock())
        with building:  # one build per version, however many ask at once
            with self._lock:
                if key in self._built:
                    return self._built[key]
            made = record_both(engine, match_id)
            with self._lock:
                self.builds += 1
                self._built[key] = made
                self._building.pop(key, None)
                while len(self._built) > self.kept:
                    self._built.popitem(last=False)
            return made

    def ahead(self, engine, stop: threading.Event, every: float = 60.0) -> None:
        """Build ahead (a thread of its own): the newest finished matches with poses, as many as are kept, again
        whenever one changed, so the first person to open a finished match's 3D recording is served a built one.
        A request that comes while its match is being built waits for that one build."""
        while not stop.is_set():
            for match_id in self._finished_with_poses(engine):
                if stop.is_set():
                    return
                try:
                    self.both(engine, match_id)
                except Exception as exc:  # noqa: BLE001 - a match that cannot be drawn is built when asked, or not
                    log.warning("the recording of match %s could not be built ahead: %s", match_id, exc)
            stop.wait(every)

    def _finished_with_poses(self, engine) -> list[int]:
        with Session(engine) as session:
            ids = session.exec(
                select(Match.id)
                .where(Match.status == MatchStatus.finished, col(Match.id).in_(select(Pose.match_id).distinct()))
                .order_by(col(Match.id).desc())
                .limit(self.kept)
            ).all()
        return [i for i in ids if i is not None]


recordings = Recordings()
