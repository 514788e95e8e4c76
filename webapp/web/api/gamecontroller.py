"""The GameController link: what the bridge receives, drops and stores."""

from fastapi import APIRouter, Request

from webapp.gamecontroller.bridge import link_of
from webapp.models import GameControllerLink

router = APIRouter(prefix="/gamecontroller", tags=["gamecontroller"])


@router.get("/link", response_model=GameControllerLink)
def link(request: Request) -> GameControllerLink:
    """Version seen, packets per second, age of the last packet, drops by kind, robots reporting."""
    return link_of(request.app.state)
