"""The store's schema: migrations reach head on an empty database and match the models exactly."""

import pytest
from alembic.autogenerate import compare_metadata
from alembic.migration import MigrationContext
from sqlalchemy import inspect, text

from webapp.db import make_engine, upgrade
from webapp.models import metadata


def test_upgrade_head_on_empty_database_leaves_no_drift(db_url):
    upgrade(db_url)
    engine = make_engine(db_url)
    with engine.connect() as conn:
        context = MigrationContext.configure(conn, opts={"compare_type": True, "render_as_batch": True})
        diff = compare_metadata(context, metadata)
        assert diff == [], f"models and migrations differ: {diff}"
        tables = set(inspect(conn).get_table_names())
    assert {"match", "agent", "event", "pose", "idempotency_record", "alembic_version"} <= tables
    engine.dispose()


def test_sqlite_runs_in_wal_mode_with_foreign_keys_and_a_busy_timeout(db_url):
    if not db_url.startswith("sqlite"):
        pytest.skip("SQLite's pragmas: this run is on PostgreSQL")
    upgrade(db_url)
    engine = make_engine(db_url)
    with engine.connect() as conn:
        assert conn.execute(text("PRAGMA journal_mode")).scalar() == "wal"
        assert conn.execute(text("PRAGMA foreign_keys")).scalar() == 1
        assert conn.execute(text("PRAGMA busy_timeout")).scalar() >= 5000
    engine.dispose()


def test_foreign_keys_refuse_an_event_of_an_unknown_agent(db_url):
    upgrade(db_url)
    engine = make_engine(db_url)
    with engine.begin() as conn:
        conn.execute(
            text(
                "INSERT INTO match (name, competition, field, home_team, away_team, rule_set, status, "
                "created_at, last_seq) "
                "VALUES ('m', '', '', 'a', 'b', 'thesis', 'scheduled', '2026-01-01', 0)"
            )
        )
    import pytest
    from sqlalchemy.exc import IntegrityError

    with pytest.raises(IntegrityError), engine.begin() as conn:
        conn.execute(
            text(
                "INSERT INTO event (match_id, seq, t, recorded_at, actor, act, args, source) "
                "VALUES (1, 1, 0, '2026-01-01', 'b1', 'walk', '{}', 'api')"
            )
        )
    engine.dispose()
