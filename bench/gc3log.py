"""GameController 3 log import benchmark: a whole game's log, made here, imported by `touchline import gc3-log`'s
own function into a fresh database.

The log: two halves (and the ready and set before each kick-off) of 14 robots sending their status message once
a second (the rate of the real RoboCup 2023 recording Touchline ships: 8,957 messages of 14 robots in a half),
each team's team messages up to its budget, a few hundred actions (penalties, set plays, goals, an undo, a
timeout), each action followed by the whole game state, as GameController 3's logger writes them (the test
suite's writer, tests/gc3log/logs.py). Figures: the import's time (goal: at most 30 s here); the time per entry
of the last tenth of the log against the first tenth (goal: flat, a ratio near 1); the import's time against
reading the log alone in the same run (the YAML parse every reader pays); the peak memory of importing the
whole log against importing its first half (goal: flat, near 1). Run: `make bench` or
`.venv/bin/python bench/gc3log.py`.
"""

from __future__ import annotations

import argparse
import itertools
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

from report import write_result  # bench/ is on the path when a benchmark runs as a script
from sqlmodel import Session

from webapp.db import make_engine, upgrade
from webapp.gc3log import importer, reader

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from tests.gc3log.logs import LogWriter

EVERY = 250  # entries between two marks of the import's progress


def game_log(path: Path, half_seconds: float, messages: int, actions: int) -> dict:
    """A game as GameController 3 logs it; answers what it holds."""
    w = LogWriter("2025", half=half_seconds, messages=messages)
    w.state()
    per_half = max(1, actions // 2)
    for half in (1, 2):
        w.set_state("standby", "waitForReady")
        w.set_state("ready", "startSetPlay", {"side": "home" if half == 1 else "away", "setPlay": "kickOff"})
        w.run(30, status=True)
        w.set_state("set", "waitForSetPlay")
        w.run(5, status=True)
        w.set_state("playing", "freeSetPlay")
        # the half's actions and team messages spread over its time
        slices = per_half // 4
        budget = messages // 2
        step = half_seconds / max(1, slices + 1)
        for i in range(slices):
            w.run(step * 0.5, status=True)
            side = "home" if i % 2 else "away"
            w.penalize(side, 2 + i % 5, "pushing", "playerPushing", 45)
            w.run(step * 0.2, status=True)
            w.start_set_play("away" if side == "home" else "home", "kickIn")
            w.run(step * 0.1, status=True)
            w.finish_set_play()
            for _ in range(max(1, budget // max(1, slices))):
                w.team_message("home")
                w.team_message("away")
            w.run(step * 0.2, status=True)
            w.unpenalize(side, 2 + i % 5)
        left = w.game["primaryTimer"]["remaining"][0]
        w.run(max(0, left), status=True)
        w.finish_half()
        if half == 1:
            w.switch_half()
    w.write(path)
    return {"entries": len(w.items), "bytes": path.stat().st_size}


def timed_import(db: Path, log: Path) -> tuple[float, list[tuple[int, float]], dict]:
    url = f"sqlite:///{db}"
    upgrade(url)
    marks: list[tuple[int, float]] = []
    start = time.perf_counter()
    with Session(make_engine(url)) as session:
        _, summary = importer.import_log(
            session, log, progress=lambda read, line: marks.append((read, time.perf_counter())), every=EVERY
        )
    return time.perf_counter() - start, marks, summary  # from the first mark on: the set-up is not an entry's


def peak_memory(db: Path, log: Path) -> int:
    tracemalloc.start()
    try:
        timed_import(db, log)
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--half", type=float, default=600.0, help="seconds of each half (default 600)")
    parser.add_argument("--messages", type=int, default=1200, help="each team's team-message budget (default 1200)")
    parser.add_argument("--actions", type=int, default=300, help="about how many actions of the operator (default 300)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        base = Path(folder)
        whole, half = base / "game.yaml", base / "half.yaml"
        made = time.perf_counter()
        held = game_log(whole, args.half, args.messages, args.actions)
        made = time.perf_counter() - made
        game_log(half, args.half / 2, args.messages // 2, args.actions // 2)
        start = time.perf_counter()
        read = sum(1 for _ in reader.entries(whole))
        parse_s = time.perf_counter() - start
        import_s, marks, summary = timed_import(base / "a.db", whole)
        # the time per entry between the progress marks: the first tenth of the log against the last
        rates = [(b[1] - a[1]) / max(1, b[0] - a[0]) for a, b in itertools.pairwise(marks)]
        tenth = max(1, len(rates) // 10)
        first, last = sum(rates[:tenth]) / tenth, sum(rates[-tenth:]) / tenth
        memory_whole = peak_memory(base / "b.db", whole)
        memory_half = peak_memory(base / "c.db", half)
    result = {
        "log": {**held, "read": read, "made_s": round(made, 2)},
        "import_s": round(import_s, 2),
        "parse_s": round(parse_s, 2),
        "import_over_parse": round(import_s / parse_s, 2) if parse_s else None,
        "entry_ms_first_tenth": round(first * 1000, 4),
        "entry_ms_last_tenth": round(last * 1000, 4),
        "last_over_first": round(last / first, 2) if first else None,
        "peak_memory_mb": {"whole": round(memory_whole / 2**20, 1), "first_half": round(memory_half / 2**20, 1)},
        "memory_whole_over_half": round(memory_whole / memory_half, 2) if memory_half else None,
        "imported": {"events": summary["events"], "poses": summary["poses"], "found": summary["found"]},
        "goal": {"import_s_at_most": 30, "met": import_s <= 30},
    }
    print(result)
    write_result("gc3log", result)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
