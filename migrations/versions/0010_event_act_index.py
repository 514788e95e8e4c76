"""events found by their act within a match: the role timeline reads a match's switches on every batch

Revision ID: 0010
Revises: 0009
Create Date: 2026-12-16

"""

from collections.abc import Sequence

from alembic import op

revision: str = "0010"
down_revision: str | None = "0009"
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None


def upgrade() -> None:
    op.create_index("ix_event_match_act", "event", ["match_id", "act"])


def downgrade() -> None:
    op.drop_index("ix_event_match_act", table_name="event")
