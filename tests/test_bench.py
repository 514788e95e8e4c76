"""Every benchmark runs in the suite at a small size, so a change that breaks one fails here, not on the day it is
next run. Each writes its figures (into a folder of the test's own), and the figures it writes are checked for
being there and being figures; how good they are is the full run's business (`make bench`), never a timed
assertion here."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[1] / "bench"

# Each benchmark, the arguments of a small run, and figures its result must hold (keys of its JSON).
SMALL = {
    "ingest": (["--poses", "2000", "--events", "1000", "--clients", "1", "--repeats", "1"], ["goal"]),
    "monitor": (["--events", "3000", "--appends", "50"], ["fold_events_per_s", "state_at_t_ms", "reelay", "goals"]),
    "pitch": (
        ["--seconds", "1", "--clients", "1", "--recording-rows", "300"],
        ["ratio_batched_per_robot", "core_share", "recording"],
    ),
    "recognition": (["--repeats", "1", "--windows", "40"], ["ratio", "roles", "windows"]),
    "gamecontroller": (
        ["--rates", "200", "--seconds", "1", "--latency-samples", "2", "--true-data-seconds", "3"],
        ["goal", "rates", "true_data"],
    ),
    "viewer": (["--repeats", "1", "--rows", "300"], ["panel_s_median", "recording_once_built_s"]),
    "gc3log": (
        ["--half", "40", "--messages", "60", "--actions", "24"],
        ["import_s", "last_over_first", "memory_whole_over_half", "goal"],
    ),
    "pages": (
        ["--clients", "1", "--rounds", "1", "--pace", "0", "--live", "5", "--crowd-logins", "2", "--crowd-tokens", "2"],
        ["pages", "failures", "login_storm", "crowd"],
    ),
}


def _finite_numbers(value) -> list[float]:
    if isinstance(value, bool):
        return []
    if isinstance(value, (int, float)):
        return [float(value)]
    if isinstance(value, dict):
        return [x for v in value.values() for x in _finite_numbers(v)]
    if isinstance(value, list):
        return [x for v in value for x in _finite_numbers(v)]
    return []


@pytest.mark.parametrize("name", sorted(SMALL))
def test_the_benchmark_runs_at_a_small_size(name, tmp_path):
    args, keys = SMALL[name]
    env = {**os.environ, "TOUCHLINE_BENCH_RESULTS": str(tmp_path)}
    done = subprocess.run(
        [sys.executable, str(BENCH / f"{name}.py"), *args], env=env, capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-4000:]
    assert "skipped" not in done.stdout.lower(), done.stdout[-2000:]
    result = json.loads((tmp_path / f"{name}.json").read_text())
    assert set(keys) <= set(result), sorted(result)
    assert not result.get("failures"), result  # a page that failed to load measured nothing
    numbers = _finite_numbers(result)
    assert numbers and all(math.isfinite(x) for x in numbers), result
