"""the GameController 3 logs imported into matches: the file, once, and what was read of it

Revision ID: 0012
Revises: 0011
Create Date: 2026-12-24

"""

from collections.abc import Sequence

import sqlalchemy as sa
import sqlmodel
from alembic import op

revision: str = "0012"
down_revision: str | None = "0011"
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None


def upgrade() -> None:
    op.create_table(
        "gamecontroller_log",
        sa.Column("id", sa.Integer(), nullable=False),
        sa.Column("match_id", sa.Integer(), nullable=False),
        sa.Column("file_name", sqlmodel.sql.sqltypes.AutoString(length=300), nullable=False),
        sa.Column("sha256", sqlmodel.sql.sqltypes.AutoString(length=64), nullable=False),
        sa.Column("summary", sa.JSON(), nullable=False),
        sa.Column("imported_at", sqlmodel.sql.sqltypes.UTCDateTime(), nullable=False),
        sa.ForeignKeyConstraint(["match_id"], ["match.id"], name=op.f("fk_gamecontroller_log_match_id_match")),
        sa.PrimaryKeyConstraint("id", name=op.f("pk_gamecontroller_log")),
        sa.UniqueConstraint("sha256", name=op.f("uq_gamecontroller_log_sha256")),
    )
    with op.batch_alter_table("gamecontroller_log", schema=None) as batch_op:
        batch_op.create_index(batch_op.f("ix_gamecontroller_log_match_id"), ["match_id"], unique=False)


def downgrade() -> None:
    with op.batch_alter_table("gamecontroller_log", schema=None) as batch_op:
        batch_op.drop_index(batch_op.f("ix_gamecontroller_log_match_id"))

    op.drop_table("gamecontroller_log")
