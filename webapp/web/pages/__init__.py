"""Server-rendered pages (Jinja2 + htmx): an htmx request gets the fragment, a full load the page."""

from fastapi import APIRouter

from webapp.web.pages import events, matches, monitor, setup, society

router = APIRouter(include_in_schema=False)
for module in (matches, events, setup, monitor, society):
    router.include_router(module.router)
