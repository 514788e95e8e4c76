"""One reader per match for its live pages: however many pages follow a match, the store is asked once per poll.

A live page (server-sent events) holds no connection. The match's feed polls the store in a worker thread with
a short checkout, renders each new row once, and keeps the newest rows; every page following the match is
served from them, and a page that fell behind (a reconnect with an old Last-Event-ID) catches up on its own
short checkouts first. The feed stops when its last page goes.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
from collections import deque
from collections.abc import Callable

from sqlalchemy import Engine
from sqlmodel import Session
from starlette.concurrency import run_in_threadpool

from webapp import store

log = logging.getLogger("touchline.feeds")
KEPT = 200  # rows a feed keeps for its pages; one fetch takes at most this many
Rows = list[tuple[int, str]]  # (seq, the row's html)


def read_rows(engine: Engine, match_id: int, after: int, render: Callable) -> Rows:
    """The match's events after `after`, oldest first, rendered; one short checkout (in a worker thread)."""
    with Session(engine) as session:
        return [(e.seq, render(e)) for e in store.list_events(session, match_id, after_seq=after, limit=KEPT)]


class MatchFeed:
    def __init__(self, engine: Engine, match_id: int, start: int, poll: float, render: Callable, gone: Callable):
        self.engine, self.match_id, self.poll, self.render, self._gone = engine, match_id, poll, render, gone
        self.base = start  # every event after `base` up to `newest` is in `rows`
        self.newest = start
        self.rows: deque[tuple[int, str]] = deque(maxlen=KEPT)
        self.followers = 0
        self._arrived = asyncio.Event()
        self._task: asyncio.Task | None = None

    def after(self, cursor: int) -> Rows | None:
        """The kept rows after `cursor`, or None when the cursor is older than what the feed keeps."""
        if cursor < self.base:
            return None
        return [row for row in self.rows if row[0] > cursor]

    async def arrival(self, timeout: float) -> None:
        """Wait for new rows, at most `timeout` seconds."""
        arrived = self._arrived
        with contextlib.suppress(TimeoutError):
            await asyncio.wait_for(arrived.wait(), timeout)

    async def _run(self) -> None:
        while self.followers > 0:
            try:
                rows = await run_in_threadpool(read_rows, self.engine, self.match_id, self.newest, self.render)
            except Exception:  # a store that fails a moment (busy, restarting): the pages wait, the feed goes on
                log.exception("the live feed of match %s could not read the store", self.match_id)
                await asyncio.sleep(self.poll)
                continue
            if rows:
                for row in rows:
                    if len(self.rows) == KEPT:
                        self.base = self.rows[0][0]
                    self.rows.append(row)
                self.newest = rows[-1][0]
                arrived, self._arrived = self._arrived, asyncio.Event()
                arrived.set()
            if len(rows) < KEPT:
                await asyncio.sleep(self.poll)

    def follow(self) -> None:
        self.followers += 1
        if self._task is None or self._task.done():
            self._task = asyncio.get_running_loop().create_task(self._run())

    def leave(self) -> None:
        self.followers -= 1
        if self.followers == 0:
            self._gone(self)  # its task ends at its next look; a page that comes later starts a new feed


class Feeds:
    """The feeds of an app, one per match followed now."""

    def __init__(self, engine: Engine, poll: float):
        self.engine, self.poll = engine, poll
        self._feeds: dict[int, MatchFeed] = {}

    def of(self, match_id: int, start: int, render: Callable) -> MatchFeed:
        """The match's feed; a new one starts after `start` (the match's newest event when the page asks)."""
        feed = self._feeds.get(match_id)
        if feed is None:
            feed = self._feeds[match_id] = MatchFeed(self.engine, match_id, start, self.poll, render, self._gone)
        return feed

    def _gone(self, feed: MatchFeed) -> None:
        if self._feeds.get(feed.match_id) is feed:
            del self._feeds[feed.match_id]

    def __len__(self) -> int:
        return len(self._feeds)
