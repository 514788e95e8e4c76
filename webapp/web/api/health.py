from fastapi import APIRouter
from sqlalchemy import text

from webapp.web.deps import SessionDep

router = APIRouter(tags=["health"])


@router.get("/health")
def health(session: SessionDep) -> dict:
    session.connection().execute(text("SELECT 1"))
    return {"status": "ok", "database": "ok"}
