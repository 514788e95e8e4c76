"""The GameController link on the pages: a fragment the match page and the GC-op's queue poll."""

from fastapi import APIRouter, Query, Request

from webapp.gamecontroller.bridge import link_of
from webapp.models import DB_INT_MAX
from webapp.web.deps import HtmxDep, render

router = APIRouter()


@router.get("/gamecontroller")
def link_page(request: Request, htmx: HtmxDep, match: int | None = Query(None, ge=1, le=DB_INT_MAX)):
    name = "gamecontroller/link.html" if htmx else "gamecontroller/get.html"
    return render(request, name, link=link_of(request.app.state), match_id=match)
