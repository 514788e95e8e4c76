"""Whether the suite can also run on PostgreSQL: prints the server's URL and exits 0 when one answers.

The URL is TOUCHLINE_TEST_POSTGRES, else the role `.ci/postgres` makes on a local server. Each test then gets a
database of its own on that server (tests/conftest.py)."""

from __future__ import annotations

import os
import sys

DEFAULT = "postgresql+psycopg://touchline:touchline@127.0.0.1:5432/postgres"


def main() -> int:
    url = os.environ.get("TOUCHLINE_TEST_POSTGRES") or DEFAULT
    try:
        from sqlalchemy import create_engine, text

        engine = create_engine(url, connect_args={"connect_timeout": 3})
        with engine.connect() as connection:
            connection.execute(text("SELECT 1"))
        engine.dispose()
    except Exception as exc:  # noqa: BLE001  any failure means: not reachable from here
        print(f"{url.split('@')[-1]}: {type(exc).__name__}", file=sys.stderr)
        return 1
    print(url)
    return 0


if __name__ == "__main__":
    sys.exit(main())
