"""What one request may cost before any route reads it: a body-size limit (413) and, for the API's writes, a
JSON body or none (415). Both answer before the body is parsed, and change nothing."""

from __future__ import annotations

import json

from starlette.types import ASGIApp, Message, Receive, Scope, Send

WRITES = {"POST", "PUT", "PATCH", "DELETE"}


class BodyTooLarge(Exception):
    pass


def _problem(status: int, loc: list[str], msg: str, kind: str):
    body = json.dumps({"detail": [{"loc": loc, "msg": msg, "type": kind}]}).encode()
    return status, body


class RequestLimits:
    def __init__(self, app: ASGIApp, max_body_bytes: int):
        self.app, self.limit = app, max_body_bytes

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        headers = {k.decode("latin-1").lower(): v.decode("latin-1") for k, v in scope.get("headers", [])}
        refusal = self._refusal(scope, headers)
        if refusal is not None:
            await _answer(send, *refusal)
            return
        received = 0
        started = False

        async def counted_receive() -> Message:
            nonlocal received
            message = await receive()
            if message["type"] == "http.request":
                received += len(message.get("body", b""))
                if received > self.limit:
                    raise BodyTooLarge
            return message

        async def tracked_send(message: Message) -> None:
            nonlocal started
            if message["type"] == "http.response.start":
                started = True
            await send(message)

        try:
            await self.app(scope, counted_receive, tracked_send)
        except BodyTooLarge:
            if not started:
                await _answer(send, *self._too_large())

    def _too_large(self):
        return _problem(
            413,
            ["header", "Content-Length"],
            f"the body is larger than {self.limit:,} bytes, the most one request may send",
            "body_too_large",
        )

    def _refusal(self, scope: Scope, headers: dict[str, str]):
        length = headers.get("content-length", "")
        if length:
            if not length.isdigit():
                return _problem(400, ["header", "Content-Length"], "must be a number of bytes", "invalid_header")
            if int(length) > self.limit:
                return self._too_large()
        has_body = (length and int(length) > 0) or "transfer-encoding" in headers
        if scope.get("path", "").startswith("/api/") and scope.get("method") in WRITES and has_body:
            media = headers.get("content-type", "").split(";", 1)[0].strip().lower()
            if media != "application/json" and not media.endswith("+json"):
                return _problem(
                    415,
                    ["header", "Content-Type"],
                    f"the API reads JSON: send Content-Type: application/json (not '{media or 'none'}')",
                    "unsupported_media_type",
                )
        return None


async def _answer(send: Send, status: int, body: bytes) -> None:
    await send(
        {
            "type": "http.response.start",
            "status": status,
            "headers": [(b"content-type", b"application/json"), (b"content-length", str(len(body)).encode())],
        }
    )
    await send({"type": "http.response.body", "body": body})
