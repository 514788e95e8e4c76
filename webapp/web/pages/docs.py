"""The API explorer: Swagger UI from the npm registry (installed by the set-up step), so /docs works offline and
under the app's own content security policy."""

from fastapi import APIRouter, Request

from webapp.web.deps import render

router = APIRouter()


@router.get("/docs")
def api_docs(request: Request):
    return render(request, "docs.html")
