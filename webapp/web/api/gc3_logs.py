"""The GameController 3 logs imported into a match: what was read, the SPL's statistics, what was skipped, and
where the monitor did not follow the log."""

from fastapi import APIRouter

from webapp import store
from webapp.gc3log.importer import logs_of
from webapp.models import GameControllerLogPublic
from webapp.web.deps import MatchId, SessionDep

router = APIRouter(prefix="/matches/{match_id}/gc3-logs", tags=["gamecontroller"])


@router.get("", response_model=list[GameControllerLogPublic])
def list_logs(match_id: MatchId, session: SessionDep):
    """Each log imported into the match (`touchline import gc3-log`), oldest first."""
    store.get_match(session, match_id)
    return logs_of(session, match_id)
