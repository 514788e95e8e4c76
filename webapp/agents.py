"""Agent keys, in one place (thesis 3.2.2): b1..b99 our robots, o1..o99 the opponent's robots, h1..h99 the
humans. A key says the agent's kind and, for a robot, its team; keys sort by kind, then by number."""

from __future__ import annotations

import re
from collections.abc import Iterable

KEY = re.compile(r"^(?P<prefix>[bho])(?P<number>[1-9][0-9]?)$")
KEY_RULE = "key must be b<n> (robot), o<n> (opponent robot) or h<n> (human), n from 1 to 99"
HUMAN, ROBOT = "human", "robot"
HOME, AWAY = "home", "away"


def is_key(text: str) -> bool:
    return KEY.match(text) is not None


def kind(key: str) -> str:
    """human or robot."""
    return HUMAN if key.startswith("h") else ROBOT


def team(key: str) -> str | None:
    """home or away for a robot; a human plays for no team."""
    if key.startswith("o"):
        return AWAY
    return HOME if key.startswith("b") else None


def is_opponent(key: str) -> bool:
    return key.startswith("o")


def number(key: str) -> int:
    return int(key[1:]) if key[1:].isdigit() else 0


def order(key: str) -> tuple[str, int]:
    """The sort key: b1, b2, ..., b10, h1, ..., o1, ... (numbers as numbers)."""
    return key[:1], number(key)


def in_order(keys: Iterable[str]) -> list[str]:
    return sorted(keys, key=order)


def robot_key(side: str, jersey: int) -> str:
    """The key of a team's robot by its jersey number (the GameController's player number)."""
    return f"{'b' if side == HOME else 'o'}{jersey}"
