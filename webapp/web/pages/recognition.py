"""The trained recognition models, with how each was trained."""

from fastapi import APIRouter, Request
from sqlmodel import col, select

from webapp.models import RecognitionModel
from webapp.web.deps import NAV, SessionDep, render

router = APIRouter()
NAV.append(("/recognition", "Recognition"))


@router.get("/recognition")
def models_page(request: Request, session: SessionDep):
    models = session.exec(select(RecognitionModel).order_by(col(RecognitionModel.id).desc())).all()
    return render(request, "recognition/list.html", models=models)
