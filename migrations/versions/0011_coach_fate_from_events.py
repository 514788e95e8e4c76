"""our team's coach messages keep no fate of their own: the GC-op's display and drop events record it

Revision ID: 0011
Revises: 0010
Create Date: 2026-12-16

"""

import json
import re
from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

revision: str = "0011"
down_revision: str | None = "0010"
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None

FATE_COLUMNS = "status = 'pending', decided_at = NULL, decided_by = NULL, decided_wall_at = NULL, reason = ''"


def upgrade() -> None:
    # The events hold each decision on our team's messages (webapp.coach.fate); the rows' copies go.
    op.execute(f"UPDATE coach_message SET {FATE_COLUMNS}, override = false WHERE team = 'home'")


def downgrade() -> None:
    """The rows' copies written back from the events, as the fate reads them (the first decision counts)."""
    bind = op.get_bind()
    events = (
        bind.execute(
            sa.text(
                "SELECT match_id, seq, t, actor, act, args, recorded_at, corrects_seq FROM event "
                "WHERE act IN ('display', 'drop') OR corrects_seq IS NOT NULL ORDER BY match_id, t, seq"
            )
        )
        .mappings()
        .all()
    )
    corrected = {(e["match_id"], e["corrects_seq"]) for e in events if e["corrects_seq"] is not None}
    done: set[tuple[int, int]] = set()
    for e in events:
        if e["act"] not in ("display", "drop") or (e["match_id"], e["seq"]) in corrected:
            continue
        args = e["args"] if isinstance(e["args"], dict) else json.loads(e["args"])
        found = re.match(r"^#(\d+) ", str(args.get("message", "")))
        if found is None or (e["match_id"], int(found.group(1))) in done:
            continue
        done.add((e["match_id"], int(found.group(1))))
        bind.execute(
            sa.text(
                "UPDATE coach_message SET status = :status, decided_at = :t, decided_by = :actor, "
                "decided_wall_at = :wall, reason = :reason, override = (:forwarded AND NOT passed) "
                "WHERE id = :id AND match_id = :match_id AND team = 'home'"
            ),
            {
                "status": "forwarded" if e["act"] == "display" else "dropped",
                "t": e["t"],
                "actor": e["actor"],
                "wall": e["recorded_at"],
                "reason": str(args.get("reason") or "")[:400],
                "forwarded": e["act"] == "display",
                "id": int(found.group(1)),
                "match_id": e["match_id"],
            },
        )
