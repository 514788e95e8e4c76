"""Server-rendered pages (Jinja2 + htmx): an htmx request gets the fragment, a full load the page."""

from fastapi import APIRouter, Depends

from webapp.web.pages import (
    auth,
    coach,
    docs,
    events,
    gamecontroller,
    matches,
    monitor,
    recognition,
    setup,
    society,
    viewer,
)
from webapp.web.security import require_page_user

router = APIRouter(include_in_schema=False)
router.include_router(auth.router)
router.include_router(coach.public)  # the display page is public by design
router.include_router(docs.router)  # the API explorer, as public as the schema it shows
router.include_router(viewer.socket)
# Every other page needs a logged-in user: a referee dashboard that anyone can write to is worthless.
protected = APIRouter(dependencies=[Depends(require_page_user)])
for module in (matches, events, setup, monitor, coach, recognition, society, viewer, gamecontroller):
    protected.include_router(module.router)
router.include_router(protected)
