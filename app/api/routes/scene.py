"""/viser/: the 3-D scene through the API's one public port.

viser listens on loopback only; this router serves its client page and relays its
websocket. ``/viser/`` opens a new configuration, ``/viser/configurations/{id}/`` a
stored one (the id travels to viser in the upstream websocket path).
"""

from __future__ import annotations

import asyncio
import contextlib

import httpx
import websockets
from fastapi import APIRouter, Request, WebSocket, WebSocketDisconnect
from fastapi.responses import RedirectResponse, Response

router = APIRouter(prefix="/viser", tags=["scene"], include_in_schema=False)


def _port(request_or_socket) -> int:
    hub = request_or_socket.app.state.scene
    if hub is None:
        raise RuntimeError("the 3-D scene is not running (serve without --no-scene)")
    return hub.port


async def _page(request: Request, path: str) -> Response:
    async with httpx.AsyncClient(base_url=f"http://127.0.0.1:{_port(request)}", timeout=30) as http:
        upstream = await http.get("/" + path, headers={"Accept-Encoding": "identity"})
    headers = {"Cache-Control": "no-cache"}
    return Response(upstream.content, status_code=upstream.status_code,
                    media_type=upstream.headers.get("content-type"), headers=headers)


@router.get("")
async def viser_root() -> RedirectResponse:
    return RedirectResponse("/viser/")


@router.get("/")
async def viser_index(request: Request) -> Response:
    return await _page(request, "")


@router.get("/configurations/{configuration_id}")
async def configuration_redirect(configuration_id: int) -> RedirectResponse:
    return RedirectResponse(f"/viser/configurations/{configuration_id}/")


@router.get("/configurations/{configuration_id}/{path:path}")
async def configuration_page(request: Request, configuration_id: int, path: str) -> Response:
    return await _page(request, path)


@router.get("/{path:path}")
async def viser_asset(request: Request, path: str) -> Response:
    return await _page(request, path)


async def _relay(socket: WebSocket, upstream_path: str) -> None:
    protocols = [p.strip() for p in socket.headers.get("sec-websocket-protocol", "").split(",") if p.strip()]
    url = f"ws://127.0.0.1:{_port(socket)}{upstream_path}"
    async with websockets.connect(url, subprotocols=protocols or None, max_size=None,
                                  compression=None) as upstream:
        await socket.accept(subprotocol=upstream.subprotocol)

        async def down() -> None:
            with contextlib.suppress(WebSocketDisconnect, websockets.ConnectionClosed, RuntimeError):
                async for message in upstream:
                    if isinstance(message, bytes):
                        await socket.send_bytes(message)
                    else:
                        await socket.send_text(message)

        async def up() -> None:
            with contextlib.suppress(WebSocketDisconnect, websockets.ConnectionClosed, RuntimeError):
                while True:
                    message = await socket.receive()
                    if message["type"] == "websocket.disconnect":
                        return
                    await upstream.send(message.get("bytes") if message.get("bytes") is not None
                                        else message.get("text", ""))

        tasks = [asyncio.create_task(down()), asyncio.create_task(up())]
        _, pending = await asyncio.wait(tasks, return_when=asyncio.FIRST_COMPLETED)
        for task in pending:
            task.cancel()
            with contextlib.suppress(asyncio.CancelledError, WebSocketDisconnect,
                                     websockets.ConnectionClosed):
                await task


@router.websocket("")
async def viser_socket(socket: WebSocket) -> None:
    await _relay(socket, "/")


@router.websocket("/configurations/{configuration_id}")
async def configuration_socket(socket: WebSocket, configuration_id: int) -> None:
    await _relay(socket, f"/?configuration={configuration_id}")
