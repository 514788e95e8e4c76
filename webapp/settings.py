"""Settings read from the environment (prefix TOUCHLINE_)."""

from functools import lru_cache

from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict


class Settings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="TOUCHLINE_", extra="ignore")

    database_url: str = Field(default="sqlite:///./touchline.db", description="SQLAlchemy URL of the match store")
    host: str = Field(default="127.0.0.1", description="address the web app binds to")
    port: int = Field(default=8000, ge=0, le=65535, description="port of the web app")
    viewer_port: int = Field(default=0, ge=-1, le=65535, description="loopback port of the 3D viewer's viser server, relayed at /viewer; 0: any free port; -1: off")
    secret_key: str | None = Field(default=None, description="signs session cookies; made and kept in the store when not given")
    login_attempts: int = Field(default=5, ge=1, description="failed logins per user and address before a pause")
    login_window_seconds: float = Field(default=300, gt=0, description="the window the failed logins are counted in")
    coach_udp_host: str = Field(default="127.0.0.1", description="address the SPL coach-message listener binds to")
    coach_udp_port: int = Field(default=3839, ge=-1, le=65535, description="its port (0: any free port; -1: no listener)")
    coach_udp_match: int | None = Field(default=None, description="the match that receives them (default: the newest live match)")
    coach_udp_teams: str = Field(default="", description="SPL team numbers of the sides, e.g. '5:home,13:away'")
    sse_poll_seconds: float = Field(default=0.5, gt=0, description="how often a live stream looks for new rows")


@lru_cache
def get_settings() -> Settings:
    return Settings()
