"""The settings of an app whose bridge listens on loopback beside a GameController's sockets."""

from __future__ import annotations

from webapp.settings import Settings


def bridge_settings(db_url: str, teams: str, **gc) -> Settings:
    """Control and status listeners on free loopback ports, the GameController at 127.0.0.1; `gc` sets its ports
    (gc_monitor_port, gc_coach_port, ...)."""
    return Settings(
        database_url=db_url,
        sse_poll_seconds=0.1,
        viewer_port=-1,
        coach_udp_port=-1,
        gc_host="127.0.0.1",
        gc_control_port=0,
        gc_status_port=0,
        spl_teams=teams,
        gc_address="127.0.0.1",
        **gc,
    )
