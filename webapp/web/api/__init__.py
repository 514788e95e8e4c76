"""JSON API under /api, one module per entity."""

from fastapi import APIRouter, Depends

from webapp.models import ERROR_RESPONSES
from webapp.web.api import (
    agents,
    coach,
    contracts,
    events,
    gamecontroller,
    gc3_logs,
    health,
    links,
    matches,
    poses,
    presses,
    recognition,
    society,
    state,
)
from webapp.web.security import require_user

router = APIRouter(prefix="/api")
router.include_router(health.router)
# Everything but the health check needs a logged-in user or a bearer token.
protected = APIRouter(dependencies=[Depends(require_user)], responses=ERROR_RESPONSES)
# the ingest routes first: a machine posts a batch every few milliseconds, and routes are matched in order
for module in (
    events,
    poses,
    matches,
    agents,
    contracts,
    coach,
    recognition,
    society,
    state,
    links,
    gamecontroller,
    gc3_logs,
    presses,
):
    protected.include_router(module.router)
router.include_router(protected)
