"""Each robot's recognised behaviour at a match time, from the newest trained model."""

from fastapi import APIRouter

from webapp import store
from webapp.acts.clock import at_or_now
from webapp.answers import BeliefsPublic
from webapp.recognition import online
from webapp.web.deps import AtDep, MatchId, SessionDep

router = APIRouter(prefix="/matches/{match_id}/beliefs", tags=["recognition"])


@router.get("", response_model=BeliefsPublic)
def get_beliefs(match_id: MatchId, session: SessionDep, t: AtDep):
    """Per robot: the posterior over behaviours from its newest poses, the answer (or undecided), its contracted
    role and its recognised role (posterior over roles from its newest 30 s, when a role model is trained); and a
    tactic the coach could send (a message that passes the requirements)."""
    match = store.get_match(session, match_id)
    return online.match_beliefs(session, match, at_or_now(session, match, t))
