"""Errors that become clear 4xx answers: each names the field (its location) and the reason."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

Loc = Sequence[str | int]


class InputError(Exception):
    """A request the rules refuse; answered with FastAPI's own shape: {"detail": [{loc, msg, type}]}."""

    def __init__(self, problems: list[dict[str, Any]], status_code: int = 422):
        super().__init__("; ".join(p["msg"] for p in problems))
        self.problems = problems
        self.status_code = status_code

    @classmethod
    def at(cls, loc: Loc, msg: str, kind: str = "value_error", status_code: int = 422, **ctx: Any) -> InputError:
        problem: dict[str, Any] = {"loc": list(loc), "msg": msg, "type": kind}
        if ctx:
            problem["ctx"] = ctx
        return cls([problem], status_code=status_code)


class Forbidden(Exception):
    """An act the society's rights do not give the caller (403); names the field where it can."""

    def __init__(self, reason: str, loc: Loc | None = None):
        super().__init__(reason)
        self.reason = reason
        self.loc = list(loc or [])


class NotFound(Exception):
    def __init__(self, what: str):
        super().__init__(what)
        self.what = what
