"""Settings read from the environment (prefix TOUCHLINE_)."""

from functools import lru_cache

from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict


class Settings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="TOUCHLINE_", extra="ignore")

    database_url: str = Field(default="sqlite:///./touchline.db", description="SQLAlchemy URL of the match store")
    database_pool: int = Field(
        default=15,
        ge=1,
        le=1000,
        description="connections to the match store kept open (PostgreSQL: within max_connections)",
    )
    database_pool_timeout: float = Field(
        default=30, gt=0, le=3600, description="seconds a request waits for a free connection before a 503"
    )
    host: str = Field(default="127.0.0.1", description="address the web app binds to")
    port: int = Field(default=8000, ge=0, le=65535, description="port of the web app")
    viewer_port: int = Field(
        default=0,
        ge=-1,
        le=65535,
        description="loopback port of the 3D viewer's viser server, relayed at /viewer; 0: any free port; -1: off",
    )
    forwarded_allow_ips: str = Field(
        default="",
        description="addresses of the reverse proxies whose X-Forwarded-For and -Proto are believed "
        "(comma-separated, as uvicorn takes them); empty: none, the connection's address is the client's",
    )
    recordings_ahead: bool = Field(
        default=True,
        description="with the 3D viewer on, build the newest finished matches' 3D recordings ahead of the first ask",
    )
    secret_key: str | None = Field(
        default=None, description="signs session cookies; made and kept in the store when not given"
    )
    login_attempts: int = Field(default=5, ge=1, description="failed logins per user and address before a pause")
    login_window_seconds: float = Field(default=300, gt=0, description="the window the failed logins are counted in")
    login_attempts_per_address: int = Field(
        default=30, ge=1, description="failed logins from one address, whatever the names, before a pause"
    )
    session_idle_seconds: float = Field(default=12 * 3600, gt=0, description="a session unused this long ends")
    session_max_seconds: float = Field(
        default=7 * 86400, gt=0, description="a session ends this long after its login, used or not"
    )
    max_body_bytes: int = Field(
        default=8 << 20, ge=1024, description="the largest request body read; a larger one is a 413"
    )
    coach_udp_host: str = Field(default="127.0.0.1", description="address the SPL coach-message listener binds to")
    coach_udp_port: int = Field(
        default=3839, ge=-1, le=65535, description="its port (0: any free port; -1: no listener)"
    )
    coach_udp_match: int | None = Field(
        default=None, description="the match that receives them (default: the newest live match)"
    )
    coach_udp_teams: str = Field(
        default="", description="SPL team numbers of the sides, e.g. '5:home,13:away' (read when spl_teams is empty)"
    )
    coach_udp_buffer: int = Field(
        default=4 << 20, ge=65536, le=1 << 28, description="receive buffer of the coach listener's socket, bytes"
    )
    spl_teams: str = Field(
        default="", description="SPL team numbers of the sides for every listener, e.g. '5:home,13:away'"
    )
    gc_host: str = Field(
        default="0.0.0.0", description="address the GameController listeners bind to (0.0.0.0 receives broadcasts)"
    )
    gc_control_port: int = Field(
        default=-1,
        ge=-1,
        le=65535,
        description="port of the control data (3838 on the field; -1: no bridge; 0: any free port)",
    )
    gc_status_port: int = Field(
        default=-1,
        ge=-1,
        le=65535,
        description="port of GC 3's forwarded status messages (3940 on the field; -1: none)",
    )
    gc_address: str = Field(
        default="", description="the GameController's address: monitor requests and approved coach messages go there"
    )
    gc_monitor_port: int = Field(
        default=3636, ge=1, le=65535, description="the GameController's port for monitor requests (GC 3)"
    )
    gc_coach_port: int = Field(
        default=3839, ge=1, le=65535, description="the GameController's port for coach messages (2014-2017)"
    )
    gc_match: int | None = Field(
        default=None, description="the match the GameController feeds (default: the newest live match)"
    )
    gc_network: str = Field(
        default="",
        description="the network the GameController sends from (e.g. 10.0.0.0/24), for a set-up of two machines; "
        "empty: only TOUCHLINE_GC_ADDRESS, or else the first GameController heard",
    )
    gc_open_match: bool = Field(
        default=True, description="when no match is live and a GameController 3 sends, open a live match for it"
    )
    gc3_rule_set: str = Field(
        default="",
        max_length=50,
        description="the rules of the matches opened for a GameController 3 (empty: by its control data's version, "
        "15 spl-2023, 16 to 18 spl-2025, five a side the Challenge Shield)",
    )
    gc_receive_buffer: int = Field(
        default=4 << 20, ge=65536, le=1 << 28, description="receive buffer of the bridge's sockets, bytes"
    )
    gc_delivery_seconds: float = Field(
        default=8.0, gt=0, le=120, description="how long a sent coach message may take to appear in the control data"
    )
    sse_poll_seconds: float = Field(default=0.5, gt=0, description="how often a live stream looks for new rows")

    def team_sides(self) -> dict[int, str]:
        """SPL team number -> 'home' or 'away', from spl_teams (or, when empty, coach_udp_teams)."""
        sides: dict[int, str] = {}
        for part in filter(None, (p.strip() for p in (self.spl_teams or self.coach_udp_teams).split(","))):
            number, _, side = part.partition(":")
            if number.strip().isdigit() and side.strip() in ("home", "away"):
                sides[int(number)] = side.strip()
        return sides


@lru_cache
def get_settings() -> Settings:
    return Settings()
