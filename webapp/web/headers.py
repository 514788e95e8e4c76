"""Security headers on every answer: a content security policy of the app's own origin, no framing, no sniffing."""

from starlette.types import ASGIApp, Message, Receive, Scope, Send

CSP = ("default-src 'self'; img-src 'self' data: blob:; style-src 'self'; script-src 'self'; connect-src 'self'; "
       "frame-ancestors 'none'; base-uri 'self'; form-action 'self'")
# The 3D view is the one page meant to sit in a frame: the match page embeds /viewer/ from the same origin.
FRAMED_PREFIXES = ("/viewer",)


class SecurityHeaders:
    def __init__(self, app: ASGIApp):
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        framed = scope.get("path", "").startswith(FRAMED_PREFIXES)

        async def send_with_headers(message: Message) -> None:
            if message["type"] == "http.response.start":
                headers = list(message.get("headers", []))
                csp = CSP.replace("frame-ancestors 'none'", "frame-ancestors 'self'") if framed else CSP
                path = scope.get("path", "")
                if path.startswith("/docs") or path.endswith("/pitch.viser") or path == "/viewer/":
                    csp = ""  # the API explorer and viser's client and player pages bring their own scripts and styles
                extra = [(b"x-content-type-options", b"nosniff"), (b"referrer-policy", b"same-origin"),
                         (b"x-frame-options", b"SAMEORIGIN" if framed else b"DENY")]
                if csp:
                    extra.append((b"content-security-policy", csp.encode()))
                message["headers"] = headers + extra
            await send(message)

        await self.app(scope, receive, send_with_headers)

