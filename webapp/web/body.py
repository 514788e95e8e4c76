"""JSON bodies parsed straight from bytes by pydantic (one pass, no intermediate dicts): the ingest path.

The route documents its body through `openapi_extra`; `register_body_schemas` puts the models in the schema.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

from fastapi import Depends, FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.openapi.utils import get_openapi
from pydantic import BaseModel, ValidationError

M = TypeVar("M", bound=BaseModel)
_BODY_MODELS: dict[str, type[BaseModel]] = {}


@dataclass(frozen=True)
class ParsedBody(Generic[M]):
    value: M
    digest: str  # sha256 of the bytes as sent: what an idempotent retry must repeat


def json_body(model: type[M]):
    _BODY_MODELS[model.__name__] = model

    async def parse(request: Request) -> ParsedBody[M]:
        raw = await request.body()
        try:
            value = model.model_validate_json(raw)
        except ValidationError as exc:
            raise RequestValidationError(
                [{**e, "loc": ("body", *e["loc"])} for e in exc.errors(include_url=False, include_context=False)]
            ) from None
        return ParsedBody(value, hashlib.sha256(raw).hexdigest())

    return Depends(parse)


def body_doc(model: type[BaseModel]) -> dict[str, Any]:
    return {
        "requestBody": {
            "required": True,
            "content": {"application/json": {"schema": {"$ref": f"#/components/schemas/{model.__name__}"}}},
        }
    }


def register_body_schemas(app: FastAPI) -> None:
    def openapi() -> dict[str, Any]:
        if app.openapi_schema:
            return app.openapi_schema
        schema = get_openapi(title=app.title, version=app.version, summary=app.summary, routes=app.routes)
        components = schema.setdefault("components", {}).setdefault("schemas", {})
        for name, model in _BODY_MODELS.items():
            model_schema = model.model_json_schema(ref_template="#/components/schemas/{model}")
            components.update(model_schema.pop("$defs", {}))
            components[name] = model_schema
        app.openapi_schema = schema
        return schema

    app.openapi = openapi  # type: ignore[method-assign]  # FastAPI's way to extend its schema
