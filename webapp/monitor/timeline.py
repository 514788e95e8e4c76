"""Time-ordered records the monitor's parts keep, searched by bisection, so a question about any t costs the
same early and late in a match.

The fold applies events in match-time order, so every log here is appended in time order and stays sorted.
"""

from __future__ import annotations

import bisect
from collections import defaultdict
from typing import Generic, TypeVar

T = TypeVar("T")


class Log(Generic[T]):
    """Values stamped with the time they began to hold: the value at t, the entries up to t."""

    def __init__(self, initial: T | None = None):
        self.times: list[float] = []
        self.values: list[T] = []
        if initial is not None:
            self.add(float("-inf"), initial)

    def add(self, t: float, value: T) -> None:
        self.times.append(t)
        self.values.append(value)

    def count(self, t: float) -> int:
        """How many entries are stamped at or before t."""
        return bisect.bisect_right(self.times, t)

    def at(self, t: float) -> T | None:
        i = self.count(t) - 1
        return self.values[i] if i >= 0 else None

    def holding(self, t: float) -> T:
        """The value at t of a log that began with an initial value, so one always holds."""
        value = self.at(t)
        if value is None:
            raise LookupError("this log began with no value")
        return value

    def index_at(self, t: float) -> int:
        return self.count(t) - 1

    def last(self, t: float, limit: int) -> list[T]:
        """The newest `limit` entries stamped at or before t, oldest first."""
        hi = self.count(t)
        return self.values[max(0, hi - limit) : hi]

    def last_stamped(self, t: float, limit: int) -> list[tuple[float, T]]:
        """`last`, each entry with its time."""
        hi = self.count(t)
        lo = max(0, hi - limit)
        return list(zip(self.times[lo:hi], self.values[lo:hi], strict=True))

    def __len__(self) -> int:
        return len(self.values)


WIDTH = 16.0  # of the buckets of `Spans`, in seconds
SHORT = 4 * WIDTH  # the longest span `Spans` keeps in its start's bucket only
WIDE = 1024.0  # of the coarse buckets of the longer spans


class Spans(Generic[T]):
    """Records alive over a span [start, end]; the ones whose span holds t, found through fixed time buckets.

    A short span is kept once, in the bucket of its start, and a question looks back over the buckets a short
    span can reach from; a long one goes into coarse buckets, a few entries whatever its length. A record whose
    end is not known yet stays among the open ones until `close`. Candidates are returned for the caller to
    test exactly: a bucket may also hold records that ended just before t."""

    def __init__(self):
        self._buckets: dict[float, list[tuple[float, float, T]]] = defaultdict(list)
        self._wide: dict[int, list[tuple[float, float, T]]] = defaultdict(list)
        self._open: dict[object, tuple[float, T]] = {}

    def add(self, start: float, end: float, record: T) -> None:
        if end - start <= SHORT:
            self._buckets[start // WIDTH].append((start, end, record))  # a float key finds its int as well
            return
        for b in range(int(start // WIDE), int(end // WIDE) + 1):
            self._wide[b].append((start, end, record))

    def open(self, key: object, start: float, record: T) -> None:
        self._open[key] = (start, record)

    def close(self, key: object, end: float) -> None:
        found = self._open.pop(key, None)
        if found is not None:
            self.add(found[0], end, found[1])

    def at(self, t: float) -> list[T]:
        buckets = self._buckets
        out = [
            r
            for b in range(int((t - SHORT) // WIDTH), int(t // WIDTH) + 1)
            for start, end, r in buckets.get(b, ())
            if start <= t <= end
        ]
        out += [r for start, end, r in self._wide.get(int(t // WIDE), ()) if start <= t <= end]
        out += [r for start, r in self._open.values() if start <= t]
        return out
