"""a match may be paused

Revision ID: 0009
Revises: 0008
Create Date: 2026-12-16

"""
from typing import Sequence, Union

from alembic import op


revision: str = '0009'
down_revision: Union[str, None] = '0008'
branch_labels: Union[str, Sequence[str], None] = None
depends_on: Union[str, Sequence[str], None] = None


def upgrade() -> None:
    # SQLite keeps the status as text; PostgreSQL's enum type learns the new value.
    if op.get_bind().dialect.name == "postgresql":
        op.execute("ALTER TYPE matchstatus ADD VALUE IF NOT EXISTS 'paused' AFTER 'live'")


def downgrade() -> None:
    op.execute("UPDATE match SET status = 'live' WHERE status = 'paused'")
