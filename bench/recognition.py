"""Recognition benchmark: the product's models against hmmlearn's Gaussian HMM (one per class) on the same windows
of the real match's first half, in the same run: for behaviours the Markov chain, the window regression and the
chain with window features (the product chooses among them per task), for roles the keeper rule (which the product
chooses for goalkeeper or field player) against the HMM on role windows.

Reported, each as a ratio model / HMM (lower is better for times, higher for throughput): training time on
the half, the online update cost per new sample (a robot's posterior over its newest transitions as each pose
arrives), and classification throughput (windows per second). Run: `make bench` or
`.venv/bin/python bench/recognition.py`. Needs the dev extra (hmmlearn).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, TypeVar

from report import write_result  # bench/ is on the path when a benchmark runs as a script

from webapp.demo import REAL_DATA
from webapp.ingest import spl_status
from webapp.recognition import recordings
from webapp.recognition.choice import SEEN_S, TASKS, chain_for
from webapp.recognition.features import kind_of
from webapp.recognition.keeper import KeeperRule
from webapp.recognition.labels import role_windows, tracks_from_poses, windows
from webapp.recognition.model import Grid
from webapp.recognition.peers import HmmPeer
from webapp.recognition.stacked import ChainWithFeatures, WindowRegression
from webapp.recognition.tracks import Track
from webapp.society.spec import load_society

T = TypeVar("T")

ROOT = Path(__file__).resolve().parents[1]
CSV = REAL_DATA  # the shipped half (webapp/demo_data), as the product loads it
REPEATS = 5
CAP: int | None = None  # the windows and online samples measured at most (all by default)


def timed(fn: Callable[[T], object], given: Callable[[], T], repeats: int | None = None) -> float:
    """The median wall time of fn over a few runs, each on what `given` makes anew outside the clock: tracks that
    have worked nothing out yet (a track keeps what is derived from it), as the product meets each new pose."""
    times = []
    for _ in range(min(repeats or REPEATS, REPEATS)):
        x = given()
        began = time.perf_counter()
        fn(x)
        times.append(time.perf_counter() - began)
    return statistics.median(times)


def unseen(tracks: Sequence[Track]) -> list[Track]:
    """The same tracks, new: nothing derived from them yet."""
    return [t.slice(0, len(t)) for t in tracks]


def unseen_examples(examples: Sequence[tuple[Track, str]]) -> list[tuple[Track, str]]:
    return list(zip(unseen([t for t, _ in examples]), [label for _, label in examples], strict=True))


def against_hmm(name: str, train: dict, online: dict, classify: dict) -> dict:
    """A model's figures as ratios to the HMM's of the same run."""
    return {
        "train_time": train[name] / train["hmm"],
        "online_update_cost": online[name] / online["hmm"],
        "classify_throughput": classify[name] / classify["hmm"],
    }


def main() -> int:
    global REPEATS, CAP
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=REPEATS, help="timed runs of each figure (the median is kept)")
    parser.add_argument("--windows", type=int, default=None, help="at most this many windows (and online samples)")
    args = parser.parse_args()
    REPEATS, CAP = args.repeats, args.windows
    params = load_society().parameters
    goal_x, length, width = params["fieldLength"].value / 2, params["fieldLength"].value, params["fieldWidth"].value
    tracks = tracks_from_poses(spl_status.poses(spl_status.read(CSV), home_team=5))
    found = windows(tracks, goal_x)[:CAP]
    examples = [(TASKS["recognise"].view(w), w.label) for w in found]
    print(f"{len(found)} windows from {len(tracks)} tracks")

    def regression(examples):
        return WindowRegression(goal_x, Grid(1, 1, length, width), kind_of("recognise")).fit(examples)

    def with_features(examples):
        chain = chain_for("recognise", goal_x, length, width)
        return ChainWithFeatures.around(chain, kind_of("recognise")).fit(examples)

    makers: dict[str, Callable[[list[tuple[Track, str]]], Any]] = {
        "chain": lambda ex: chain_for("recognise", goal_x, length, width).fit(ex),  # the product's chain
        "window_regression": regression,
        "chain_with_features": with_features,
        "hmm": lambda ex: HmmPeer(goal_x).fit(ex),
    }
    train = {name: timed(make, lambda: unseen_examples(examples)) for name, make in makers.items()}
    fitted = {name: make(unseen_examples(examples)) for name, make in makers.items()}
    seen_n = int(SEEN_S / 0.3)
    # online: as each sample of the longest track arrives, the posterior over the newest transitions (the HMM's
    # answer over the same samples)
    longest = max(tracks, key=len)
    steps = range(seen_n + 1, len(longest))[:CAP]
    views = [longest.slice(i - seen_n - 1, i) for i in steps]
    tracks_seen = [track for track, _ in examples]

    def answers(name: str, seen) -> None:
        model = fitted[name]
        if name == "hmm":
            for t in seen:
                model.predict(t)
        else:
            for t in seen:
                model.beliefs(t, seen_n)

    online = {name: timed(lambda v, n=name: answers(n, v), lambda: unseen(views), 3) / len(steps) for name in makers}
    classify = {
        name: len(tracks_seen) / timed(lambda v, n=name: answers(n, v), lambda: unseen(tracks_seen)) for name in makers
    }
    result = {
        "windows": len(found),
        "online_samples": len(steps),
        "train_s": train,
        "online_update_ms": {k: v * 1000 for k, v in online.items()},
        "classify_per_s": classify,
        **{f"ratio_{name}": against_hmm(name, train, online, classify) for name in makers if name != "hmm"},
    }
    result["ratio"] = result.pop("ratio_chain")
    for name in makers:
        if name == "hmm":
            continue
        f = against_hmm(name, train, online, classify)
        print(
            f"{name}: training {train[name] * 1000:.1f} ms against the HMM's {train['hmm'] * 1000:.1f} ms (ratio "
            f"{f['train_time']:.3f}), online update per sample ({len(steps)} samples) {online[name] * 1e6:.0f} us "
            f"against {online['hmm'] * 1e6:.0f} us (ratio {f['online_update_cost']:.2f}), classification "
            f"{classify[name]:,.0f} windows/s against {classify['hmm']:,.0f} (ratio {f['classify_throughput']:.2f})"
        )
    result["roles"] = roles(goal_x, length, width)
    print(f"written to {write_result('recognition', result)}")
    return 0


def roles(goal_x: float, length: float, width: float) -> dict:
    """The keeper rule against the HMM on the half's 30-s role windows (each robot among its team-mates)."""
    rec = recordings.read(str(CSV), length=length, width=width, progress=sys.stdout)
    found = role_windows(rec.tracks, rec.roles.get)[:CAP]
    examples = [(w.track, w.label) for w in found]

    def rule(examples):
        return KeeperRule(goal_x, Grid(1, 1, length, width)).fit(examples)

    def hmm(examples):
        return HmmPeer(goal_x, "role").fit(examples)

    train = {
        "keeper_rule": timed(rule, lambda: unseen_examples(examples)),
        "hmm": timed(hmm, lambda: unseen_examples(examples), 3),
    }
    ours, peer = rule(unseen_examples(examples)), hmm(unseen_examples(examples))
    size = len(found[0].track)  # a role window's samples
    longest = max(rec.tracks, key=len)
    steps = range(size, len(longest))[:CAP]
    views = [longest.slice(i - size, i) for i in steps]
    online = {
        "keeper_rule": timed(lambda v: [ours.beliefs(t) for t in v], lambda: unseen(views), 3) / len(steps),
        "hmm": timed(lambda v: [peer.predict(t) for t in v], lambda: unseen(views), 3) / len(steps),
    }
    tracks_seen = [track for track, _ in examples]
    classify = {
        "keeper_rule": len(tracks_seen) / timed(lambda v: [ours.classify(t) for t in v], lambda: unseen(tracks_seen)),
        "hmm": len(tracks_seen) / timed(lambda v: [peer.predict(t) for t in v], lambda: unseen(tracks_seen), 3),
    }
    ratio = against_hmm("keeper_rule", train, online, classify)
    print(
        f"roles, {len(found)} windows: keeper rule training {train['keeper_rule'] * 1000:.1f} ms against the HMM's "
        f"{train['hmm'] * 1000:.1f} ms (ratio {ratio['train_time']:.3f}), online update "
        f"{online['keeper_rule'] * 1e6:.0f} us against {online['hmm'] * 1e6:.0f} us (ratio "
        f"{ratio['online_update_cost']:.2f}), classification {classify['keeper_rule']:,.0f} windows/s against "
        f"{classify['hmm']:,.0f} (ratio {ratio['classify_throughput']:.2f})"
    )
    return {
        "windows": len(found),
        "online_samples": len(steps),
        "train_s": train,
        "online_update_ms": {k: v * 1000 for k, v in online.items()},
        "classify_per_s": classify,
        "ratio": ratio,
    }


if __name__ == "__main__":
    sys.exit(main())
