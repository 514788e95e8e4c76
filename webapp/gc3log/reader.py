"""A GameController 3 log (YAML), read entry by entry: memory stays flat whatever the game's length.

The GameController writes one YAML sequence, an item per entry (`game_controller_core/src/log.rs`,
`game_controller_runtime/src/logger.rs`):

    - timestamp: {secs: 12, nanos: 5000000}     # since the GameController started, not match time
      entry: !gameState
        phase: firstHalf
        ...

Each item starts with "- " at the line's start, so the file is cut there and each item parsed alone (libyaml
where it is installed). Entries are tagged (`!metadata`, `!action`, `!gameState`, `!statusMessage`,
`!teamMessage`, `!monitorRequest`; timers `!started` and behaviours `!expire` inside) and the last of an intact
log is a plain `end`. What cannot be read (an item cut off, an unknown tag, a timestamp that is no time) is
reported with its line as a `Damage` and the reader goes on with the next item.
"""

from __future__ import annotations

import gzip
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

KINDS = ("metadata", "action", "gameState", "statusMessage", "teamMessage", "monitorRequest")
ITEM_LINES_MAX = 20_000  # the largest item a GameController writes is a game state (~300 lines): a bound


@dataclass(frozen=True)
class Entry:
    line: int  # where the item starts in the file (1-based)
    at: float  # s since the GameController started
    kind: str  # one of KINDS, or "end"
    body: dict


@dataclass(frozen=True)
class Damage:
    line: int
    what: str


class Tagged(dict):
    """A mapping read under a tag (`!started`), which a plain mapping cannot tell."""

    tag: str = ""


try:
    _Base: Any = yaml.CSafeLoader  # libyaml: several times as fast
except AttributeError:  # pragma: no cover - a PyYAML built without libyaml
    _Base = yaml.SafeLoader


class _Loader(_Base):
    pass


def _tagged(loader, suffix: str, node):
    if suffix in KINDS or suffix == "started":
        if not isinstance(node, yaml.MappingNode):
            raise yaml.constructor.ConstructorError(None, None, f"!{suffix} is not a mapping", node.start_mark)
        value = Tagged(loader.construct_mapping(node, deep=True))
        value.tag = suffix
        return value
    if suffix == "expire":
        return {"expire": loader.construct_sequence(node, deep=True)}
    raise UnknownTag(suffix, node.start_mark.line)


class UnknownTag(Exception):
    def __init__(self, tag: str, line: int):
        super().__init__(f"unknown tag !{tag}")
        self.tag, self.line = tag, line


_Loader.add_multi_constructor("!", _tagged)


def _open(path: Path):
    if path.suffix == ".gz":
        return gzip.open(path, "rt", encoding="utf-8", errors="replace")
    return path.open("r", encoding="utf-8", errors="replace")


def _items(path: Path) -> Iterator[tuple[int, str]]:
    """The top-level items: (first line, text)."""
    with _open(path) as f:
        start, lines = 0, list[str]()
        for number, line in enumerate(f, 1):
            if line.startswith("- ") or line.rstrip("\r\n") == "-":
                if lines:
                    yield start, "".join(lines)
                start, lines = number, [line]
            elif lines:
                lines.append(line)
                if len(lines) > ITEM_LINES_MAX:
                    yield start, ""  # an item no GameController writes: reported, then skipped to the next
                    lines = []
            elif line.strip() and not line.lstrip().startswith("#") and line.strip() != "---":
                yield number, line  # text before the first item: not a sequence
        if lines:
            yield start, "".join(lines)


def _seconds(value: Any) -> float | None:
    if isinstance(value, dict) and isinstance(value.get("secs"), int) and isinstance(value.get("nanos"), int):
        return value["secs"] + value["nanos"] / 1e9
    return None


def entries(path: Path) -> Iterator[Entry | Damage]:
    """Each entry of the log in order, or the damage that took its place."""
    for line, text in _items(path):
        if not text:
            yield Damage(line, f"an item of more than {ITEM_LINES_MAX} lines: not a GameController entry")
            continue
        if not text.startswith("-"):
            yield Damage(line, "text outside the log's sequence of entries")
            continue
        try:
            loaded = yaml.load(text, Loader=_Loader)  # a safe loader that knows the log's own tags
        except UnknownTag as exc:
            yield Damage(line + exc.line, str(exc))
            continue
        except yaml.YAMLError as exc:
            mark = getattr(exc, "problem_mark", None)
            where = line + (mark.line if mark is not None else 0)
            problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
            yield Damage(where, f"not YAML the GameController writes (cut off?): {problem}")
            continue
        item = loaded[0] if isinstance(loaded, list) and len(loaded) == 1 else None
        if not isinstance(item, dict) or "entry" not in item:
            yield Damage(line, "an item without an entry")
            continue
        at = _seconds(item.get("timestamp"))
        if at is None:
            yield Damage(line, "an entry without a timestamp {secs, nanos}")
            continue
        entry = item["entry"]
        if entry == "end":
            yield Entry(line, at, "end", {})
        elif isinstance(entry, Tagged) and entry.tag in KINDS:
            yield Entry(line, at, entry.tag, dict(entry))
        else:
            yield Damage(line, f"an entry of no kind the GameController logs: {str(entry)[:60]!r}")
