"""Which control packets are read: packet order with restarts by request, and true data against delayed data.

GameController 3 restarts a monitor's true-data sender at packet number 0 on each request
(game_controller_runtime/src/lib.rs, game_controller_net/src/control_message_sender.rs of RoboCup-SPL/GameController3).
"""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from webapp.gamecontroller.streams import ASK_AFTER, TRUE_DATA_HOLD, PacketOrder, TrueDataShare


def test_a_numbering_restarted_by_a_request_is_taken_at_once_and_old_stragglers_are_not():
    order = PacketOrder()
    for n in range(50, 58):
        assert order.accept("RGTD", n, at=n * 0.5) == "new"
    order.expect_restart("RGTD", 29.0)
    assert order.accept("RGTD", 0, at=29.01) == "requested"
    assert order.accept("RGTD", 58, at=29.02) == "stale"  # the cancelled sender's last, late
    assert [order.accept("RGTD", n, at=29.5 + n) for n in (1, 2, 3)] == ["new"] * 3


def test_without_a_request_a_low_number_is_a_straggler_until_three_say_restart():
    order = PacketOrder()
    order.accept("RGTD", 57, at=0.0)
    assert order.accept("RGTD", 0, at=0.5) == "stale"
    assert order.accept("RGTD", 1, at=1.0) == "stale"
    assert order.accept("RGTD", 2, at=1.5) == "restart"


def test_a_request_near_the_wrap_keeps_the_new_numbering():
    order = PacketOrder()
    order.accept("RGTD", 254, at=0.0)
    order.expect_restart("RGTD", 0.1)
    assert order.accept("RGTD", 0, at=0.2) == "requested"
    assert order.accept("RGTD", 1, at=0.7) == "new"  # 1 is 3 after 254 too: the new numbering decides


@given(st.lists(st.integers(0, 255), min_size=1, max_size=60), st.integers(1, 40))
def test_every_packet_of_a_sender_restarted_by_each_request_is_read(start_numbers, per_sender):
    """However often a request restarts the sender, each of its packets is read once."""
    order, t, read = PacketOrder(), 0.0, 0
    order.accept("RGTD", start_numbers[0], at=t)
    for _ in start_numbers[1:]:
        t += 5.0
        order.expect_restart("RGTD", t)
        for n in range(per_sender):
            t += 0.5
            read += order.accept("RGTD", n % 256, at=t) in ("new", "requested")
    assert read == per_sender * (len(start_numbers) - 1)


def test_true_data_is_asked_for_only_after_a_second_without_it():
    share = TrueDataShare()
    assert share.should_ask(0.0)
    share.asked(0.0)
    assert not share.should_ask(0.5)
    assert share.takes("RGTD", 0.6)
    assert not share.should_ask(0.6 + ASK_AFTER - 0.01) and share.should_ask(0.6 + ASK_AFTER)


def test_the_players_delayed_data_is_not_read_while_true_data_flows():
    share = TrueDataShare()
    assert share.takes("RGme", 0.0)
    assert share.takes("RGTD", 1.0)
    assert not share.takes("RGme", 1.2) and not share.takes("RGme", 1.0 + TRUE_DATA_HOLD - 0.01)
    assert share.takes("RGme", 1.0 + TRUE_DATA_HOLD)
    assert share.as_dict() == {"true_data": 1, "delayed_data": 2, "true_share": round(1 / 3, 4)}


def test_true_data_that_arrived_but_waits_to_be_read_asks_for_nothing():
    """A worker behind its queue has not read the newest true data; its arrival alone keeps the bridge from asking
    again (a request would restart the numbering of the packets still waiting, and drop them as stragglers)."""
    share = TrueDataShare()
    share.asked(0.0)
    share.heard(0.5)
    assert not share.should_ask(1.2) and share.should_ask(0.5 + ASK_AFTER)
