"""The results table of docs/recognition.md, made from the recordings by one command (`touchline recognition
table`), so the figures it states are the figures the evaluation gives.

Each row is one task on one recording, evaluated as `touchline recognition evaluate` does (k folds by player,
pooled, fixed seeds); the table sits between two markers on that page and `--write` replaces it there.
"""

from __future__ import annotations

import re
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from webapp.recognition import choice, recordings
from webapp.recognition import evaluate as ev
from webapp.recognition.labels import GOALKEEPER, OPP, OWN, role_windows, windows

BEGIN, END = "<!-- results: made by `touchline recognition table` -->", "<!-- end of results -->"
SPL_FIRST_HALF = "shared/data/spl-rc2023-bhuman-htwk/first-half.csv"
SKILLCORNER = "kloppy:skillcorner"
PEERS = ("markov_chain", "markov_chain_thesis", "naive_floor", "gaussian_hmm", "logistic_regression")
HEADER = (
    "| task | data | Touchline | Touchline chain | thesis chain | naive floor | Gaussian HMM | logistic regression "
    "| Touchline, split by time | goals |\n"
    "|---|---|---|---|---|---|---|---|---|---|"
)


@dataclass(frozen=True)
class Row:
    task: str
    label: str  # the first cell
    data: str  # what the data is called in the second cell
    recording: str


def rows(spl: str, skillcorner: str | None = SKILLCORNER) -> list[Row]:
    out = [
        Row("recognise", "recognise", "first half", spl),
        Row("anticipate", "anticipate", "first half", spl),
        Row("role", "role (GK / field)", "first half", spl),
    ]
    if skillcorner:
        out.append(Row("role", "role (4 classes)", "SkillCorner", skillcorner))
    return out


def task_windows(
    task: str,
    specs: Sequence[str],
    goal_x: float,
    length: float,
    width: float,
    progress=sys.stderr,
    home_team: int = 5,
    provider: str = "skillcorner",
    frames: int | None = None,
) -> list:
    """The labelled windows of a task from recordings: behaviours for recognise and anticipate, roles for role."""

    def label(rec: recordings.Recording) -> list:
        if task == "role":
            return role_windows(rec.tracks, rec.roles.get, rec.role_window_s)
        return windows(rec.tracks, goal_x)

    return recordings.windows_of(
        list(specs),
        label,
        home_team=home_team,
        length=length,
        width=width,
        provider=provider,
        progress=progress,
        frames=frames,
    )


def evaluate_row(row: Row, goal_x: float, length: float, width: float, progress: Callable[[str], None]) -> dict:
    found = task_windows(row.task, [row.recording], goal_x, length, width, progress=sys.stderr)
    return ev.run(row.task, found, goal_x, length, width, folds=5, progress=progress, by_time=one_half([row.recording]))


def one_half(recordings: Sequence[str]) -> bool:
    """Whether the recordings are one SPL half (a GameController status log), which is also split by time."""
    return len(recordings) == 1 and recordings[0].lower().endswith((".csv", ".csv.gz"))


def _undecided(m: dict) -> str:
    return f"{100 * m['undecided']:.1f} % undecided"


def _cell(report: dict, name: str, main: bool = False, split: str | None = None) -> str:
    if (split or report["headline"]) not in report["splits"]:
        return ""
    m = report["splits"][split or report["headline"]]["models"].get(name)
    if m is None:
        return ""
    classes = report["classes"]
    if classes == [OWN, OPP]:
        p = f"{m['classes'][OWN]['precision']:.3f} / {m['classes'][OPP]['precision']:.3f}"
        return f"P {p}, macro-F1 {m['macro_f1']:.3f}, {_undecided(m)}" if main else f"{p}, {m['macro_f1']:.3f}"
    if GOALKEEPER in classes and len(classes) == 2:
        gk = m["classes"][GOALKEEPER]
        head = f"GK P {gk['precision']:.3f} R {gk['recall']:.3f}"
        return f"{head}, macro-F1 {m['macro_f1']:.3f}, {_undecided(m)}" if main else f"{head}, {m['macro_f1']:.3f}"
    return f"macro-F1 {m['macro_f1']:.3f}, {_undecided(m)}" if main else f"{m['macro_f1']:.3f}"


def _chosen(report: dict) -> str:
    """Which model the product was on the k folds: each is chosen on its fold's training windows."""
    found = [c["chosen"] for c in report["splits"][report["headline"]].get("chosen", []) if c]
    if not found:
        return ""
    counts = {n: found.count(n) for n in dict.fromkeys(found)}
    return "; " + ", ".join(f"{choice.DESCRIBED[n]} in {k} of {len(found)} folds" for n, k in counts.items())


def _goals(report: dict) -> str:
    """The goals missed by player, by name and figure; those of the split by time as a count, or by name and figure
    where every goal by player is met."""

    def said(goals: list[dict]) -> str:
        return "; ".join(f"{g['what']} {g['value']:.3f} (goal {g['target']:.3f})" for g in goals)

    timed = [g for g in report["goals"] if g["split"] == choice.TIME_SPLIT]
    missed = [g for g in report["goals"] if not g["met"] and g["split"] != choice.TIME_SPLIT]
    missed_in_time = [g for g in timed if not g["met"]]
    if not missed and not missed_in_time:
        return "all met"
    text = f"missed: {said(missed)}" if missed else "all met by player"
    if missed_in_time:
        text += f"; split by time: {len(missed_in_time)} missed of {len(timed)}"
        text += "" if missed else f" ({said(missed_in_time)})"
    return text


def markdown_row(row: Row, report: dict) -> str:
    who = "robots" if one_half([row.recording]) else "players"
    data = f"{row.data}, {report['windows']:,} windows, {report['players']} {who}"
    cells = [
        row.label,
        data,
        _cell(report, "touchline", main=True) + _chosen(report),
        *(_cell(report, p) for p in PEERS),
        _cell(report, "touchline", split=choice.TIME_SPLIT),
    ]
    return "| " + " | ".join([*cells, _goals(report)]) + " |"


def table(lines: Sequence[str]) -> str:
    return "\n".join([BEGIN, HEADER, *lines, END])


def write(readme: Path, made: str) -> None:
    """Put the table on the page between its markers."""
    text = readme.read_text()
    start, end = text.index(BEGIN), text.index(END) + len(END)
    readme.write_text(text[:start] + made + text[end:])


def stated(readme: Path) -> dict[str, str]:
    """The page's rows as it states them, by their first cell."""
    text = readme.read_text()
    block = text[text.index(BEGIN) : text.index(END)]
    return {
        line.split("|")[1].strip(): line for line in block.splitlines() if line.startswith("| ") and "---" not in line
    }


def figures(line: str) -> list[float]:
    """The numbers of a row, in order (1,233 is one number)."""
    return [float(n.replace(",", "")) for n in re.findall(r"\d[\d,]*(?:\.\d+)?", line)]
