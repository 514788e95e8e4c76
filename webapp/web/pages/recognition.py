"""The trained recognition models, with how each was trained."""

from fastapi import APIRouter, Request

from webapp.recognition import online
from webapp.web.deps import NAV, SessionDep, render

router = APIRouter()
NAV.append(("/recognition", "Recognition"))


@router.get("/recognition")
def models_page(request: Request, session: SessionDep):
    return render(request, "recognition/list.html", models=online.stored_models(session))
