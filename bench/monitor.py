"""Monitor benchmark: fold a synthetic match with every scene type (100k events by default).

Reports, in one run: events per second of the fold (the best of three folds); the cost of an event early in
the match (the first 10k events) and late (the last 10k of 100k), which must stay within 1.3x of each other;
the cost of appending one event to a folded match against refolding it from scratch; the time of a state-at-t
question; and a cross-check of one property against reelay (a past-time metric temporal logic monitor): the
a-ref's obligation N1 for robot b3, "(not apply) since[10:] decide", the same verdicts at every sample, and the
speed ratio.
Goals: at least 100k events/s; early and late cost within 1.3x; a state-at-t question's median within 10 ms.
It says whether the monitor's hot modules run compiled (the set-up step compiles them with mypyc, setup.py); with
`--pure` it runs them as plain Python instead, in a child process, and reports the compiled fold's speed against
theirs.

Run: `make bench` or `.venv/bin/python bench/monitor.py [--events N]`.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

from report import write_result  # bench/ is on the path when a benchmark runs as a script

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # the synthetic match lives in tests/

if __name__ == "__main__" and "--pure" in sys.argv:
    from pure_python import read_monitor_from_source

    read_monitor_from_source()

from tests.synthetic import AGENTS, CONTRACTS, events
from webapp.monitor import fold as fold_module  # after the choice of compiled or plain
from webapp.monitor.fold import EventView, Monitor, fold, long_lived
from webapp.society.spec import load_society

ROBOT = "b3"


def ours_overdue(monitor: Monitor, t: float) -> bool:
    """N1 for ROBOT: decided more than 10 s ago and not applied since (a late apply ends it)."""
    for o in monitor.norms.instances:
        if o.rule.id != "N1" or o.bindings.get("B") != ROBOT or o.created_at > t:
            continue
        unmet = o.fulfilled_at is None or o.fulfilled_at > t
        if o.deadline is not None and t > o.deadline and unmet and (o.late_at is None or o.late_at > t):
            return True
    return False


def reelay_verdicts(stream: list[EventView], samples: list[float]) -> tuple[dict[float, bool], float, int]:
    from reelay.dense_timed_monitor import dense_timed_monitor

    monitor = dense_timed_monitor(pattern="(not {apply}) since[10:] {decide}")
    points: dict[float, dict] = {}
    for e in stream:
        if e.act == "decide-penalty" and e.args.get("robot") == ROBOT:
            points.setdefault(e.t, {})["decide"] = True
        if e.act == "apply-penalty" and e.args.get("robot") == ROBOT:
            points.setdefault(e.t, {})["apply"] = True
    for s in samples:
        points.setdefault(s, {})
    times = sorted(points)
    value, changes, verdict = False, [], {}
    start = time.perf_counter()
    for tt in times:
        out = monitor.update(
            {"time": tt, "decide": points[tt].get("decide", False), "apply": points[tt].get("apply", False)}
        )
        changes += out
    elapsed = time.perf_counter() - start
    changes.sort(key=lambda c: c["time"])
    i = 0
    for s in sorted(samples):
        while i < len(changes) and changes[i]["time"] <= s:
            value = bool(changes[i]["value"])
            i += 1
        verdict[s] = value
    return verdict, elapsed, len(times)


def correction_cost(society, stream: list[EventView]) -> dict:
    """A correction of the newest act, and an act entered 10 s late, on the whole match, as the live monitor
    folds them (webapp.monitor.checkpoints: from the checkpoint that follows behind); each on a fresh copy, the
    median of three."""
    from webapp.monitor.checkpoints import CheckpointedMonitor

    newest = stream[-1]

    def timed(event: EventView) -> tuple[float, int]:
        live = CheckpointedMonitor(lambda: Monitor(society, CONTRACTS, AGENTS), stream)
        live.rebuild()
        refolded = len(live.pending)
        start = time.perf_counter()
        path = live.feed([event])
        took = time.perf_counter() - start
        assert path == "from the checkpoint", path
        return took, refolded

    fix = EventView(newest.seq + 1, newest.t, newest.actor, newest.act, dict(newest.args), corrects_seq=newest.seq)
    late = EventView(newest.seq + 1, newest.t - 10, "h1", "inform", {"receiver": "society", "content": "'late'"})
    fixes = sorted(timed(fix) for _ in range(3))
    lates = sorted(timed(late)[0] for _ in range(3))
    from webapp.monitor.checkpoints import LAG

    return {
        "lag_s": LAG,
        "events_refolded": fixes[1][1],
        "correction_ms": fixes[1][0] * 1000,
        "late_entry_ms": lates[1] * 1000,
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--events", type=int, default=100_000)
    parser.add_argument("--appends", type=int, default=1000)
    parser.add_argument("--pure", action="store_true", help="only the fold, its hot modules as plain Python (JSON)")
    args = parser.parse_args()
    compiled = not str(fold_module.__file__).endswith(".py")
    society = load_society()
    stream = events(args.events + args.appends)
    base, extra = stream[: args.events], stream[args.events :]

    window = min(10_000, len(base) // 2)
    chunk = 1000
    starts = range(0, len(base), chunk)

    def timed_fold(paused: bool) -> tuple[Monitor, float, list[float]]:
        """A whole fold, with the time of each run of `chunk` events."""
        monitor = Monitor(society, CONTRACTS, AGENTS)
        spans = []
        with long_lived() if paused else contextlib.nullcontext():
            start = time.perf_counter()
            for i in starts:
                begun = time.perf_counter()
                for e in base[i : i + chunk]:
                    monitor.apply(e)
                spans.append(time.perf_counter() - begun)
            return monitor, time.perf_counter() - start, spans

    def early_late(spans: list[float]) -> tuple[float, float]:
        n = max(1, window // chunk)
        return sum(spans[:n]) / window, sum(spans[-n:]) / window

    # As the server replays a match (the collector running: it is the process's, and a request never pauses
    # it), three times: these machines' timings move by tens of percent between runs, so the best run is the
    # rate, and each run of events is timed at its fastest of the three (what an event costs without the
    # machine's interruptions). Once beside it as an offline fold does it (the collector paused,
    # webapp.monitor.fold.long_lived).
    _, plain_s, plain_spans = timed_fold(paused=True)
    plain_early, plain_late = early_late(plain_spans)
    runs = [timed_fold(paused=False) for _ in range(3)]
    monitor, fold_s, _ = min(runs, key=lambda r: r[1])
    fastest = [min(r[2][k] for r in runs) for k in range(len(starts))]
    early_s, late_s = early_late(fastest)
    if args.pure:
        print(json.dumps({"compiled": compiled, "fold_events_per_s": args.events / fold_s}))
        return 0
    # the same fold with the hot modules as plain Python, in a child process (a module is either compiled or not)
    child = subprocess.run(
        [sys.executable, __file__, "--pure", "--events", str(args.events)], capture_output=True, text=True, check=True
    )
    pure = json.loads(child.stdout.strip().splitlines()[-1])

    start = time.perf_counter()
    for e in extra:
        monitor.apply(e)
    append_each = (time.perf_counter() - start) / max(1, len(extra))
    start = time.perf_counter()
    fold(society, CONTRACTS, AGENTS, stream)
    refold = time.perf_counter() - start

    correction = correction_cost(society, stream)

    end = stream[-1].t
    query_times = []
    for frac in (0.1, 0.2, 0.25, 0.33, 0.5, 0.6, 0.75, 0.8, 0.9, 0.95, 1.0):
        start = time.perf_counter()
        monitor.state(end * frac)
        query_times.append(time.perf_counter() - start)

    samples = sorted(
        {e.t + 0.25 for e in stream[:20000]} | {e.t + 10.5 for e in stream[:20000] if e.act == "decide-penalty"}
    )
    small = Monitor(society, CONTRACTS, AGENTS)
    start = time.perf_counter()
    for e in stream[:20000]:
        small.apply(e)
    ours_20k = time.perf_counter() - start
    theirs, reelay_s, reelay_updates = reelay_verdicts(stream[:20000], samples)
    ours = {s: ours_overdue(small, s) for s in samples}
    disagree = [s for s in samples if ours[s] != theirs[s]]

    result = {
        "events": args.events,
        "compiled": compiled,
        "fold_events_per_s": args.events / fold_s,
        "plain_python_fold_events_per_s": pure["fold_events_per_s"] if not pure["compiled"] else None,
        "compiled_vs_plain_python": (args.events / fold_s) / pure["fold_events_per_s"] if compiled else None,
        "fold_events_per_s_runs": [args.events / r[1] for r in runs],
        "fold_events_per_s_fastest_chunks": args.events / sum(fastest),
        "event_us": {
            "first_10k": early_s * 1e6,
            "last_10k": late_s * 1e6,
            "late_vs_early": late_s / early_s,
        },
        "offline_fold_collector_paused": {
            "events_per_s": args.events / plain_s,
            "first_10k_us": plain_early * 1e6,
            "last_10k_us": plain_late * 1e6,
            "late_vs_early": plain_late / plain_early,
        },
        "append_one_ms": append_each * 1000,
        "refold_ms": refold * 1000,
        "append_vs_refold": append_each / refold,
        "state_at_t_ms": {"median": statistics.median(query_times) * 1000, "max": max(query_times) * 1000},
        "reelay": {
            "property": "(not {apply}) since[10:] {decide}  (N1 for b3)",
            "samples": len(samples),
            "overdue_samples": sum(ours.values()),
            "disagreements": len(disagree),
            "first_disagreements": disagree[:5],
            "reelay_updates_per_s": reelay_updates / reelay_s,
            "touchline_events_per_s_all_norms": 20000 / ours_20k,
        },
        "goals": {"fold_events_per_s": 150_000, "late_vs_early": 1.3, "state_at_t_median_ms": 10, "correction_ms": 50},
        "correction_ms": correction["correction_ms"],
        "correction": correction,
    }
    write_result("monitor", result)
    print(
        f"fold: {result['fold_events_per_s']:,.0f} events/s over {args.events:,} events (goal 150,000), as "
        f"the server replays, best of 3 runs ({', '.join(f'{r:,.0f}' for r in result['fold_events_per_s_runs'])}); "
        f"{result['fold_events_per_s_fastest_chunks']:,.0f} events/s with each 1,000 events at their fastest"
    )
    if compiled:
        print(
            f"  compiled with mypyc; the same fold as plain Python (a child process): "
            f"{result['plain_python_fold_events_per_s']:,.0f} events/s, so {result['compiled_vs_plain_python']:.2f}x"
        )
    else:
        print("  as plain Python: the hot modules were not compiled (run `make setup`)")
    plain = result["offline_fold_collector_paused"]
    print(
        f"  offline, the collector paused: {plain['events_per_s']:,.0f} events/s; "
        f"{plain['first_10k_us']:.1f} us early, {plain['last_10k_us']:.1f} us late "
        f"(late/early = {plain['late_vs_early']:.2f})"
    )
    cost = result["event_us"]
    print(
        f"cost of an event (each 1,000 at their fastest of 3): {cost['first_10k']:.1f} us over the first {window:,}, "
        f"{cost['last_10k']:.1f} us over the last {window:,} "
        f"(late/early = {cost['late_vs_early']:.2f}, goal at most 1.3)"
    )
    print(
        f"append one event: {result['append_one_ms']:.3f} ms; refold from scratch: {result['refold_ms']:,.0f} ms "
        f"(append/refold = {result['append_vs_refold']:.2e})"
    )
    c = result["correction"]
    print(
        f"a correction of the newest act on this match, as the live monitor folds it (from its checkpoint "
        f"{c['lag_s']:.0f} s behind: {c['events_refolded']:,} events): {c['correction_ms']:.1f} ms; a late entry "
        f"10 s back: {c['late_entry_ms']:.1f} ms; from the start, as before checkpoints: {refold * 1000:,.0f} ms "
        f"(goal at most 50 ms: {'met' if c['correction_ms'] <= 50 and c['late_entry_ms'] <= 50 else 'MISSED'})"
    )
    print(
        f"state at t: median {result['state_at_t_ms']['median']:.1f} ms, max "
        f"{result['state_at_t_ms']['max']:.1f} ms (goal: median at most 10 ms)"
    )
    r = result["reelay"]
    print(
        f"reelay cross-check on {r['samples']:,} samples ({r['overdue_samples']} overdue): "
        f"{r['disagreements']} disagreements; "
        f"reelay {r['reelay_updates_per_s']:,.0f} updates/s on one property vs Touchline "
        f"{r['touchline_events_per_s_all_norms']:,.0f} "
        "events/s on every norm and scene (ratio "
        f"{r['touchline_events_per_s_all_norms'] / r['reelay_updates_per_s']:.2f})"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
