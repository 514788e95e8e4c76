"""a match may be paused; a coach message keeps when it was decided by the wall clock

Revision ID: 0009
Revises: 0008
Create Date: 2026-12-16

"""

from collections.abc import Sequence

import sqlalchemy as sa
import sqlmodel
from alembic import op

revision: str = "0009"
down_revision: str | None = "0008"
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None


def upgrade() -> None:
    # SQLite keeps the status as text; PostgreSQL's enum type learns the new value.
    if op.get_bind().dialect.name == "postgresql":
        op.execute("ALTER TYPE matchstatus ADD VALUE IF NOT EXISTS 'paused' AFTER 'live'")
    with op.batch_alter_table("coach_message", schema=None) as batch_op:
        batch_op.add_column(sa.Column("decided_wall_at", sqlmodel.sql.sqltypes.UTCDateTime(), nullable=True))


def downgrade() -> None:
    with op.batch_alter_table("coach_message", schema=None) as batch_op:
        batch_op.drop_column("decided_wall_at")
    op.execute("UPDATE match SET status = 'live' WHERE status = 'paused'")
