"""The 3D viewer from the dashboard's own origin: viser's client page, and its websocket relayed to the viser
server, so one port serves everything and the dashboard's login covers the 3D view."""

from __future__ import annotations

import asyncio
from urllib.parse import urlsplit

from fastapi import APIRouter, WebSocket
from fastapi.responses import HTMLResponse
from sqlmodel import Session
from starlette.concurrency import run_in_threadpool
from starlette.requests import Request
from websockets.asyncio.client import connect
from websockets.typing import Subprotocol

from webapp.pitch.client_page import STYLE_HASHES, client_html, with_nonce
from webapp.pitch.service import RELAY_HEADER
from webapp.web.headers import new_nonce, nonce_policy
from webapp.web.security import live_sockets, principal_from_cookie, session_key

router = APIRouter()  # the page: behind the login like every page
socket = APIRouter()  # the websocket: it checks the session cookie itself (page dependencies read an HTTP request)
LOG_IN_FIRST = 4401  # websocket close codes in the application range
FOREIGN_ORIGIN = 4403


def same_origin(websocket: WebSocket) -> bool:
    """A browser names the page that opened a websocket; it must be this dashboard (clients that are not
    browsers send no Origin, and have to hold a session cookie all the same)."""
    origin = websocket.headers.get("origin")
    if origin is None:
        return True
    return urlsplit(origin).netloc == websocket.headers.get("host", "")


@router.get("/viewer/")
def viewer_page(request: Request):
    if getattr(request.app.state, "pitch", None) is None:
        return HTMLResponse("<p>The 3D viewer is off (TOUCHLINE_VIEWER_PORT=-1).</p>", status_code=503)
    nonce = new_nonce()
    return HTMLResponse(
        with_nonce(client_html(), nonce), headers={"Content-Security-Policy": nonce_policy(nonce, True, STYLE_HASHES)}
    )


def _upstream(app) -> str:
    return f"ws://127.0.0.1:{app.state.pitch.port}"


@socket.websocket("/viewer")
async def viewer_socket(websocket: WebSocket) -> None:
    app = websocket.app
    if getattr(app.state, "pitch", None) is None:
        await websocket.close(code=1013, reason="the 3D viewer is off")
        return
    if not same_origin(websocket):
        # a page of another site cannot open the viewer with the visitor's cookie (cross-site websocket hijacking)
        await websocket.close(code=FOREIGN_ORIGIN, reason="the viewer opens from the dashboard's own pages only")
        return

    def signed_in(touch: bool = True):
        with Session(app.state.engine) as session:
            return principal_from_cookie(websocket, session, touch=touch), session_key(websocket, session)

    principal, key = await run_in_threadpool(signed_in)  # a pool checkout may wait: never on the event loop
    if principal is None or key is None:
        await websocket.close(code=LOG_IN_FIRST, reason="log in to the dashboard first")
        return
    protocols = [p.strip() for p in websocket.headers.get("sec-websocket-protocol", "").split(",") if p.strip()]
    async with connect(
        _upstream(app),
        subprotocols=[Subprotocol(p) for p in protocols] or None,
        max_size=None,
        compression=None,
        additional_headers={RELAY_HEADER: app.state.pitch.relay_secret},
    ) as upstream:
        await websocket.accept(subprotocol=upstream.subprotocol)
        live_sockets.add(key, websocket)

        async def to_viewer() -> None:
            async for message in upstream:
                if isinstance(message, bytes):
                    await websocket.send_bytes(message)
                else:
                    await websocket.send_text(message)

        async def to_viser() -> None:
            while True:
                message = await websocket.receive()
                if message["type"] == "websocket.disconnect":
                    return
                if message.get("bytes") is not None:
                    await upstream.send(message["bytes"])
                elif message.get("text") is not None:
                    await upstream.send(message["text"])

        async def session_lasts() -> None:
            # an open viewer does not keep its session alive: once the session ends (idle, too old, logged out
            # elsewhere) the viewer closes, as the pages would send it to the login
            settings = app.state.settings
            every = max(0.2, min(30.0, settings.session_idle_seconds / 4))
            while True:
                await asyncio.sleep(every)
                still, _ = await run_in_threadpool(signed_in, False)
                if still is None:
                    await websocket.close(code=LOG_IN_FIRST, reason="the session has ended: log in again")
                    return

        tasks = [
            asyncio.create_task(to_viewer()),
            asyncio.create_task(to_viser()),
            asyncio.create_task(session_lasts()),
        ]
        try:
            _, pending = await asyncio.wait(tasks, return_when=asyncio.FIRST_COMPLETED)
            for task in pending:
                task.cancel()
        finally:
            live_sockets.discard(key, websocket)
