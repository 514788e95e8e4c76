"""Turning a posted form into a model, with the errors keyed by field for inline display."""

from __future__ import annotations

from typing import Annotated, Any, TypeVar

from fastapi import Depends, Request
from pydantic import BaseModel, ValidationError

M = TypeVar("M", bound=BaseModel)


async def form_dict(request: Request) -> dict[str, str]:
    form = await request.form()
    return {k: v for k, v in form.items() if isinstance(v, str)}


# A posted form, read on the event loop before the route runs: a route taking it can be a plain function, which
# FastAPI runs in a worker thread, so its store work (and any wait for a pooled connection) is off the loop.
FormDep = Annotated[dict[str, str], Depends(form_dict)]


def in_words(msg: str) -> str:
    """A validation message as a person reads it, not as the validator writes it."""
    msg = msg.removeprefix("Value error, ")
    replacements = {
        "String should have at least 1 character": "cannot be empty",
        "Input should be a valid number, unable to parse string as a number": "must be a number",
        "Input should be a valid integer, unable to parse string as an integer": "must be a whole number",
        "Field required": "is needed",
        "Input should be ": "must be ",
    }
    for old, new in replacements.items():
        if msg.startswith(old):
            return new + msg[len(old) :]
    return msg


def parse_form(model: type[M], data: dict[str, Any]) -> tuple[M | None, dict[str, str]]:
    try:
        return model.model_validate(data), {}
    except ValidationError as exc:
        errors: dict[str, str] = {}
        for err in exc.errors():
            name = str(err["loc"][0]) if err["loc"] else "__all__"
            errors.setdefault(name, in_words(err["msg"]))
        return None, errors
