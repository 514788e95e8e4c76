"""GameController 3's true data kept: the bridge beside a sender that behaves as GC 3's runtime, over loopback UDP.

The runtime restarts a monitor's true-data sender at packet number 0 on every request
(game_controller_runtime/src/lib.rs of RoboCup-SPL/GameController3, commit 7d965fa); the SPL's own monitor asks
again only after a second without true data, and so does the bridge.
"""

from __future__ import annotations

import re
import time

import httpx
import pytest

from tests.gamecontroller import wire
from tests.gamecontroller.gc3 import GC3Runtime
from tests.gamecontroller.network import bridge_settings
from tests.helpers import LiveServer, free_port, wait
from webapp.settings import Settings

HOME, AWAY = 5, 13


def packet(version: int):
    def build(header: bytes, number: int) -> bytes:
        return wire.control_18(
            header=header,
            packet_number=number,
            version=version,
            state=0,
            kicking_team=HOME,
            teams=({"number": HOME}, {"number": AWAY}),
        )

    return build


@pytest.fixture
def runtime():
    gc = GC3Runtime(0, packet(15))
    yield gc
    gc.close()


@pytest.fixture
def settings(db_url, runtime) -> Settings:
    return bridge_settings(db_url, f"{HOME}:home,{AWAY}:away", gc_monitor_port=runtime.monitor_port)


def test_true_data_is_asked_for_once_kept_whole_and_asked_for_again_when_it_stops(app, runtime, admin_token):
    with LiveServer(app, free_port()) as server:
        bridge = app.state.gamecontroller
        runtime.control_port = bridge.listener.control_port
        runtime.start()
        wait(lambda: bridge.stats.true_data.read["true"] >= 1)
        delayed_before = bridge.stats.true_data.read["delayed"]
        time.sleep(4.0)
        assert runtime.requests == 1  # true data flows: no request restarts it
        wait(lambda: bridge.stats.true_data.read["true"] >= runtime.true_sent - 1)
        assert bridge.stats.true_data.read["delayed"] == delayed_before  # the players' data is not read meanwhile
        assert "reordered" not in bridge.stats.counts
        # the true data stops: after a second without it the bridge asks again, and the restarted numbering is read
        runtime.serving = False
        wait(lambda: runtime.requests >= 2, timeout=5.0)
        runtime.serving = True
        sent_then = runtime.true_sent
        time.sleep(2.0)
        wait(lambda: bridge.stats.true_data.read["true"] >= runtime.true_sent - 1)
        assert runtime.true_sent - sent_then >= 3
        assert bridge.stats.counts["true data restarted by a request"] >= 1
        assert "reordered" not in bridge.stats.counts and "restarts" not in bridge.stats.counts
        link = bridge.link()
        assert link["version"] == 15 and link["era"] == "GameController 3, 2023" and link["true_share"] > 0.8
        # the link page says which GameController, under which rules, and how much of it was true data
        page = httpx.get(f"{server.url}/gamecontroller", headers={"Authorization": f"Bearer {admin_token}"}).text
        assert "RGTD version 15 (GameController 3, 2023)" in page
        assert 'rule set <a href="/society?rule_set=spl-2023">' in page  # the match it opened, under the 2023 rules
        shown = re.search(r"Read: (\d+) packets of true data \(RGTD\), (\d+) of the players' delayed data", page)
        assert shown and int(shown.group(1)) >= runtime.true_sent - 2 and int(shown.group(2)) <= 2
