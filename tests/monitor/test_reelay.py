"""Cross-check: N1 for one robot against reelay's past-time MTL monitor on the same synthetic stream."""

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))
reelay = pytest.importorskip("reelay", reason="reelay is a test and bench dependency: pip install -e '.[dev]'")

from monitor import ours_overdue, reelay_verdicts  # noqa: E402  (bench/monitor.py)

from tests.synthetic import AGENTS, CONTRACTS, events  # noqa: E402
from webapp.monitor.fold import Monitor  # noqa: E402
from webapp.society.spec import load_society  # noqa: E402


def test_same_verdicts_as_reelay():
    stream = events(4000)
    monitor = Monitor(load_society(), CONTRACTS, AGENTS)
    for e in stream:
        monitor.apply(e)
    samples = sorted({e.t + 0.25 for e in stream} | {e.t + 10.5 for e in stream if e.act == "decide-penalty"})
    theirs, _, _ = reelay_verdicts(stream, samples)
    ours = {s: ours_overdue(monitor, s) for s in samples}
    assert sum(ours.values()) > 20  # the stream has late and missing applications for b3
    assert [s for s in samples if ours[s] != theirs[s]] == []
