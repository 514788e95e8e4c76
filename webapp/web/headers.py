"""Security headers on every answer: a content security policy, no framing, no sniffing.

Every answer gets the app's own-origin policy unless its route set a stricter one of its own: viser's client and
player pages carry their code inline, so they get a policy with a nonce for this answer alone (see
`nonce_policy`), never 'unsafe-inline'."""

import secrets

from starlette.types import ASGIApp, Message, Receive, Scope, Send

CSP = (
    "default-src 'self'; img-src 'self' data: blob:; style-src 'self'; script-src 'self'; connect-src 'self'; "
    "frame-ancestors 'none'; base-uri 'self'; form-action 'self'"
)
# The 3D view is the one page meant to sit in a frame: the match page embeds /viewer/ from the same origin.
FRAMED_PREFIXES = ("/viewer",)


def new_nonce() -> str:
    return secrets.token_urlsafe(18)


def nonce_policy(nonce: str, framed: bool = False, style_hashes: tuple[str, ...] = ()) -> str:
    """For viser's client: its nonced loader decodes WebAssembly (fetched from a data: URL) and then adds its own style
    and module script; `style_hashes` are style elements of known content that its code adds without the nonce.
    'unsafe-eval': a WebAssembly module of the client (Emscripten's embind) builds its call wrappers with
    `new Function`, for which a policy has no hash or nonce; inline code stays forbidden, and the page carries
    nothing a visitor wrote."""
    ancestors = "'self'" if framed else "'none'"
    styles = " ".join(f"'sha256-{h}'" for h in style_hashes)
    return (
        f"default-src 'self'; script-src 'nonce-{nonce}' 'strict-dynamic' 'wasm-unsafe-eval' 'unsafe-eval'; "
        f"style-src 'self' 'nonce-{nonce}' {styles}; img-src 'self' data: blob:; font-src 'self' data:; "
        f"worker-src 'self' blob:; connect-src 'self' data: blob:; frame-ancestors {ancestors}; base-uri "
        "'self'; form-action 'self'"
    )


class SecurityHeaders:
    def __init__(self, app: ASGIApp):
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        framed = scope.get("path", "").startswith(FRAMED_PREFIXES)

        started = False

        async def send_with_headers(message: Message) -> None:
            nonlocal started
            if message["type"] == "http.response.start":
                started = True
                headers = list(message.get("headers", []))
                extra = [
                    (b"x-content-type-options", b"nosniff"),
                    (b"referrer-policy", b"same-origin"),
                    (b"x-frame-options", b"SAMEORIGIN" if framed else b"DENY"),
                ]
                if not any(name.lower() == b"content-security-policy" for name, _ in headers):
                    csp = CSP.replace("frame-ancestors 'none'", "frame-ancestors 'self'") if framed else CSP
                    extra.append((b"content-security-policy", csp.encode()))
                message["headers"] = headers + extra
            await send(message)

        try:
            await self.app(scope, receive, send_with_headers)
        except Exception:
            # an unexpected error: the 500 carries the headers too (the server's own error page, outside this
            # middleware, would not); the error goes on up to be logged, the answer already sent
            if not started:
                body = b"Internal Server Error"
                await send_with_headers(
                    {
                        "type": "http.response.start",
                        "status": 500,
                        "headers": [
                            (b"content-type", b"text/plain; charset=utf-8"),
                            (b"content-length", b"%d" % len(body)),
                        ],
                    }
                )
                await send_with_headers({"type": "http.response.body", "body": body})
            raise
