"""JSON bodies parsed straight from bytes by pydantic (one pass, no intermediate dicts): the ingest path.

The route documents its body through `openapi_extra`; `register_body_schemas` puts the models in the schema.
A body of thousands of rows may be read as plain dicts (`json_rows`): the same fields and constraints, derived
from the model (so declared once), with the same errors, at a third of the cost of building a model per row.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from functools import cache
from typing import Annotated, Any, Generic, NotRequired, TypeVar, get_args, get_origin

from fastapi import Depends, FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.openapi.utils import get_openapi
from pydantic import BaseModel, ConfigDict, TypeAdapter, ValidationError, with_config
from typing_extensions import TypedDict  # pydantic reads typing's TypedDict only from Python 3.12

M = TypeVar("M", bound=BaseModel)
V = TypeVar("V")
_BODY_MODELS: dict[str, type[BaseModel]] = {}


@dataclass(frozen=True)
class ParsedBody(Generic[V]):
    value: V
    digest: str  # sha256 of the bytes as sent: what an idempotent retry must repeat


def _parser(model: type[BaseModel], validate):
    _BODY_MODELS[model.__name__] = model

    async def parse(request: Request) -> ParsedBody:
        raw = await request.body()
        try:
            value = validate(raw)
        except ValidationError as exc:
            raise RequestValidationError(
                [{**e, "loc": ("body", *e["loc"])} for e in exc.errors(include_url=False, include_context=False)]
            ) from None
        return ParsedBody(value, hashlib.sha256(raw).hexdigest())

    return Depends(parse)


def json_body(model: type[M]):
    """The body as `model`."""
    return _parser(model, model.model_validate_json)


def json_rows(model: type[BaseModel]):
    """The body as plain dicts shaped like `model` (its nested models too), every default filled in."""
    return _parser(model, TypeAdapter(plain_shape(model)).validate_json)


def _plain(annotation: Any) -> Any:
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return plain_shape(annotation)
    origin = get_origin(annotation)
    if origin is list:
        return list[_plain(get_args(annotation)[0])]  # type: ignore[misc]
    return annotation


@cache
def plain_shape(model: type[BaseModel]) -> Any:
    """A TypedDict with `model`'s fields, constraints, defaults and extra-field rule."""
    checks = model.__pydantic_decorators__
    if checks.model_validators or checks.field_validators or checks.validators or checks.root_validators:
        raise TypeError(f"{model.__name__} checks in Python, which a plain shape would leave out")
    fields: dict[str, Any] = {}
    for name, info in model.model_fields.items():
        shaped = Annotated[_plain(info.annotation), info]  # type: ignore[valid-type]
        fields[name] = shaped if info.is_required() else NotRequired[shaped]
    shape = TypedDict(f"{model.__name__}Row", fields)  # type: ignore[misc]
    return with_config(ConfigDict(extra=model.model_config.get("extra") or "ignore"))(shape)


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
