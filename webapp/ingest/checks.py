"""What an imported file must hold before anything of it is stored: finite numbers, player numbers a
GameController can send, positions on the rule set's field and its border strip.

An importer checks the whole file first and refuses it with the first line that breaks a rule and why; only a
file that passes makes a match or changes one. A compressed file is read through `bounded`, so a small file
cannot expand into more than an importer is willing to read.
"""

from __future__ import annotations

import gzip
import io
import math
from dataclasses import dataclass
from pathlib import Path

from webapp.gamecontroller.packets import PLAYERS_18
from webapp.society.spec import Society

MAX_EXPANDED = 1 << 30  # 1 GiB: an official log of a whole game is a few hundred MB


class Refused(ValueError):
    """A file an importer does not take, with the line (or record) and the reason."""


@dataclass(frozen=True)
class FieldBounds:
    """Where a robot can be: the field and its border strip, in mm from the centre (own-team frame)."""

    x: float
    y: float

    @classmethod
    def of(cls, society: Society) -> FieldBounds:
        p = society.parameters
        border = p["borderStrip"].value if "borderStrip" in p else 0.0
        return cls.around(p["fieldLength"].value, p["fieldWidth"].value, border)

    @classmethod
    def around(cls, length: float, width: float, border: float) -> FieldBounds:
        return cls(length / 2 + border, width / 2 + border)

    def position(self, where: str, x: float, y: float) -> None:
        if abs(x) > self.x or abs(y) > self.y:  # an infinite position is off the field too
            raise Refused(
                f"{where}: position ({x:g}, {y:g}) mm is off the field and its border strip "
                f"(|x| <= {self.x:g}, |y| <= {self.y:g})"
            )
        finite(where, x=x, y=y)


def finite(where: str, **values: float | None) -> None:
    for name, value in values.items():
        if value is not None and not math.isfinite(value):
            raise Refused(f"{where}: {name} is {value}, not a finite number")


def player_number(where: str, number: int) -> None:
    """GameController 3 numbers a team's players 1 to 20 (MAX_NUM_PLAYERS in RoboCupGameControlData.h)."""
    if not 1 <= number <= PLAYERS_18:
        raise Refused(f"{where}: player number {number} is not one a GameController sends (1 to {PLAYERS_18})")


class _Bounded(io.RawIOBase):
    """A decompressed stream that stops with Refused past `limit` bytes."""

    def __init__(self, inner, limit: int, name: str):
        self.inner, self.limit, self.name, self.read_so_far = inner, limit, name, 0

    def readable(self) -> bool:
        return True

    def readinto(self, buffer) -> int:
        data = self.inner.read(len(buffer))
        self.read_so_far += len(data)
        if self.read_so_far > self.limit:
            raise Refused(f"{self.name} expands past {self.limit >> 20} MiB: more than an importer reads")
        buffer[: len(data)] = data
        return len(data)

    def close(self) -> None:
        self.inner.close()
        super().close()


def bounded(path: Path, limit: int = MAX_EXPANDED):
    """A text stream of the file, gunzipped when its name ends in .gz, and bounded in what it may expand to."""
    if path.suffix != ".gz":
        return path.open(newline="", encoding="utf-8", errors="strict")
    raw = _Bounded(gzip.open(path, "rb"), limit, path.name)  # noqa: SIM115 - closed with the stream it is in
    return io.TextIOWrapper(io.BufferedReader(raw), newline="", encoding="utf-8", errors="strict")
