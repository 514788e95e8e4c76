"""The GameController link on the pages: a fragment the match page and the GC-op's queue poll."""

from fastapi import APIRouter, Query, Request

from webapp.gamecontroller.bridge import link_of
from webapp.models import DB_INT_MAX
from webapp.web.deps import HtmxDep, render_part

router = APIRouter()


@router.get("/gamecontroller")
def link_page(request: Request, htmx: HtmxDep, match: int | None = Query(None, ge=1, le=DB_INT_MAX)):
    link = link_of(request.app.state)
    return render_part(request, htmx, "gamecontroller/link.html", "gamecontroller/get.html", link=link, match_id=match)
