"""The studio's server: FastAPI over one :class:`~inbetweener.studio.document.Document`.

The page never evaluates tracks: it asks for curve samples (``/api/samples``, the same evaluator as
``bake``) and for frames (``/api/frame``, the same renderer as ``render``, cached per revision), and
sends operations (``/api/edit``, ``/api/drag``).  Every open page hears of every new revision on the
WebSocket ``/api/ws``, so two tabs show one document.

Because this server writes files, it trusts nothing: it answers only when the Host header names
it (DNS rebinding), refuses state-changing requests and WebSocket handshakes from another Origin,
sends no CORS headers, wants the per-launch token on every API call, serves only its own static
files and the assets inside the scene's folder, limits request bodies, and evaluates no strings.
"""

from __future__ import annotations

import asyncio
import json
from pathlib import Path
from urllib.parse import unquote

from fastapi import Request, WebSocket  # at the top: FastAPI reads the handlers' annotations from here

from ..errors import InputError
from ..lru import LRU
from .document import Document, StaleRevision, channel_of

STATIC = Path(__file__).parent / "static"
MAX_BODY = 1 << 20  # bytes of a request's JSON
FRAMES_KEPT = 256  # viewport frames cached, by revision, time and scale


def _choices() -> dict:
    """What the page's menus and fields offer, each from where it is defined: the modes of every kind
    with their fields (the registry's), the shape kinds with theirs (the model's), easings, handles."""
    from ..channels import registry
    from ..curves.bezier import HANDLE_TYPES
    from ..easing import PRESETS
    from ..model.shapes import SHAPES
    from ..model.tracks import ValueTrack

    return {
        "interpolation": list(registry.names("value")),
        "orientation": list(registry.names("orientation")),
        "modes": {kind: {m["name"]: m for m in registry.describe(kind)} for kind in registry.KINDS},
        "shapes": {kind: _shape_fields(cls) for kind, cls in SHAPES.items()},
        "ease": list(PRESETS),
        "handle": list(HANDLE_TYPES),
        "params": {p: ValueTrack.model_fields[p].default for p in ("back", "amplitude", "period")},
    }


def _shape_fields(cls) -> dict:
    """A shape kind's fields as the inspector edits them: name -> {schema, default}, ``kind`` left out."""
    schema = cls.model_json_schema()
    return {
        name: {"schema": prop, "default": prop.get("default")}
        for name, prop in schema.get("properties", {}).items()
        if name != "kind"
    }


def create_app(document: Document, token: str, host: str = "127.0.0.1", port: int = 8765):
    """The ASGI application serving ``document`` at http://host:port, for holders of ``token``."""
    from fastapi import FastAPI, WebSocketDisconnect
    from fastapi.responses import FileResponse, JSONResponse, Response

    app = FastAPI(docs_url=None, redoc_url=None, openapi_url=None)
    hosts = {f"{h}:{port}" for h in {host, "127.0.0.1", "localhost"}}
    origins = {f"http://{h}" for h in hosts}
    sockets: set = set()
    lock = asyncio.Lock()

    def refuse(status: int, message: str):
        return JSONResponse({"error": message}, status_code=status)

    @app.middleware("http")
    async def guard(request: Request, call_next):
        if request.headers.get("host") not in hosts:
            return refuse(403, "unknown Host header")
        origin = request.headers.get("origin")
        if request.method not in ("GET", "HEAD") and origin is not None and origin not in origins:
            return refuse(403, f"requests from {origin} are refused")
        raw = unquote(unquote(request.url.path))
        if ".." in raw.split("/") or "\\" in raw:
            return refuse(404, "not found")
        if request.url.path.startswith("/api/"):
            given = request.headers.get("x-studio-token") or request.query_params.get("token")
            if given != token:
                return refuse(401, "this studio's token is missing or wrong")
            if int(request.headers.get("content-length") or 0) > MAX_BODY:
                return refuse(413, f"a request body is at most {MAX_BODY} bytes")
        return await call_next(request)

    async def body(request: Request) -> dict:
        data = await request.body()
        if len(data) > MAX_BODY:
            raise InputError(f"a request body is at most {MAX_BODY} bytes", "body")
        try:
            value = json.loads(data or b"{}")
        except ValueError:
            raise InputError("the request body is not JSON", "body") from None
        if not isinstance(value, dict):
            raise InputError("the request body is a JSON object", "body")
        return value

    async def answer(action, request: Request | None = None):
        """Run an edit (given the request's JSON body when there is a request): the new state, told
        to every page; a refused edit, or a body that is no JSON object: its located message."""
        try:
            given = await body(request) if request is not None else None
        except InputError as e:
            return refuse(400, str(e))
        async with lock:
            try:
                action(given) if request is not None else action()
            except StaleRevision as e:
                return refuse(409, str(e))
            except InputError as e:
                return refuse(400, str(e))
            state = document.state()
        await broadcast(state)
        return state

    async def broadcast(state: dict):
        for ws in list(sockets):
            try:
                await ws.send_json({"revision": state["revision"]})
            except Exception:  # a closed page
                sockets.discard(ws)

    @app.get("/")
    async def index():
        return FileResponse(STATIC / "index.html")

    @app.get("/static/{name}")
    async def static(name: str):
        path = STATIC / name
        if not path.is_file() or path.parent != STATIC:
            return refuse(404, "not found")
        return FileResponse(path)

    @app.get("/assets/{name:path}")
    async def asset(name: str):
        folder = Path(document.base).resolve()
        path = (folder / name).resolve()
        if not path.is_relative_to(folder) or not path.is_file():
            return refuse(404, "not found")
        return FileResponse(path)

    @app.get("/api/state")
    async def state():
        scene = document.scene()
        return {
            **document.state(),
            "document": document.doc,
            "duration": scene.duration,
            "fps": scene.fps,
            "choices": _choices(),
        }

    @app.post("/api/edit")
    async def edit(request: Request):
        return await answer(lambda b: document.apply(b.get("op") or {}, b.get("revision")), request)

    @app.post("/api/drag/{phase}")
    async def drag(phase: str, request: Request):
        actions = {
            "begin": lambda b: document.begin(b.get("revision")),
            "update": lambda b: document.update(b.get("op") or {}),
            "commit": lambda b: document.commit(),
            "cancel": lambda b: document.cancel(),
        }
        if phase not in actions:
            return refuse(404, "not found")
        return await answer(actions[phase], request)

    @app.post("/api/undo")
    async def undo():
        return await answer(document.undo)

    @app.post("/api/redo")
    async def redo():
        return await answer(document.redo)

    @app.post("/api/save")
    async def save(request: Request):
        return await answer(lambda b: document.save(b.get("revision")), request)

    @app.get("/api/disk")
    async def disk():
        async with lock:
            try:
                what = document.check_disk()
            except InputError as e:  # the file now on disk is no scene: the document stays
                return {"disk": "broken", "error": str(e), **document.state()}
        if what == "reloaded":
            await broadcast(document.state())
        return {"disk": what, **document.state()}

    @app.post("/api/reload")
    async def reload():
        return await answer(document.reload)

    @app.post("/api/overwrite")
    async def overwrite():
        return await answer(document.overwrite)

    job: dict = {}  # the render the page started: its Progress, file and outcome

    @app.post("/api/render")
    async def render_film(request: Request):
        from ..outputs.render import require_drawable

        def start(b):
            document.based_on(b.get("revision"))
            if job.get("state") == "running":
                raise StaleRevision("a render is running: wait for it to finish", "render")
            scene = document.scene()
            require_drawable(scene, str(document.path))
            out = document.path.with_suffix(".mp4")
            job.update(state="running", file=out.name, error=None, bar=_silent_progress(scene.frame_count()))
            asyncio.get_running_loop().run_in_executor(None, _render, scene, out)

        return await answer(start, request)

    def _render(scene, out: Path):
        from ..outputs.render import render

        try:
            render(scene, str(out), progress=job["bar"])
            job["state"] = "done"
        except InputError as e:
            job.update(state="failed", error=str(e))
        except Exception as e:  # noqa: BLE001 - told to the page, which started it
            job.update(state="failed", error=f"the render failed: {e}")

    @app.get("/api/render/events")
    async def render_events():
        """Server-sent events: the render's progress every tenth of a second until it ends."""
        from fastapi.responses import StreamingResponse

        async def events():
            while True:
                state = job.get("state")
                bar = job.get("bar")
                report = {
                    "state": state,
                    "done": bar.done if bar else 0,
                    "total": bar.total if bar else 0,
                    "file": job.get("file"),
                    "error": job.get("error"),
                }
                yield f"data: {json.dumps(report)}\n\n"
                if state != "running":
                    return
                await asyncio.sleep(0.1)

        return StreamingResponse(events(), media_type="text/event-stream", headers={"Cache-Control": "no-store"})

    @app.get("/api/samples")
    async def samples(object: str, track: str, n: int = 200):  # noqa: A002 - the protocol's name
        import numpy as np

        n = max(2, min(int(n), 20_000))
        scene = document.scene()
        channel = channel_of(scene, object, track)
        if channel is None:
            return refuse(404, f"no track {object}.{track}")
        times = np.linspace(0.0, scene.duration, n)
        keys = np.asarray(channel.times, dtype=float)
        at_keys = np.asarray(channel(keys), dtype=float)
        out = {
            "revision": document.revision,
            "times": times.tolist(),
            "values": np.asarray(channel(times)).tolist(),
            "keys": keys.tolist(),
            "key_values": at_keys.tolist(),
        }
        described = channel.describe()
        handles, values = described.handles, described.values
        # Bézier handles, where the track's own values are what it shows (not a color in another space)
        shows_own = (
            values is not None
            and not described.discrete
            and values.size == at_keys.size
            and np.allclose(values.reshape(at_keys.shape), at_keys)
        )
        if handles is not None and shows_own:
            lx, ly, rx, ry = (np.asarray(h, dtype=float).reshape(at_keys.shape) for h in handles)
            out["handles"] = {"left": [lx.tolist(), ly.tolist()], "right": [rx.tolist(), ry.tolist()]}
        return out

    frames = LRU(FRAMES_KEPT)  # (revision, t, scale) -> PNG

    @app.get("/api/frame")
    async def frame(t: float = 0.0, scale: float = 1.0):
        if not 0 < scale <= 4:
            return refuse(400, "scale is in (0, 4]")
        key = (document.revision, round(float(t), 9), float(scale))
        png = frames.get(key)
        if png is None:  # the scene of that revision, taken with it: an edit meanwhile cannot slip into its frame
            png = frames.put(key, await asyncio.to_thread(_frame_png, document.scene(), key[1], key[2]))
        return Response(png, media_type="image/png", headers={"Cache-Control": "no-store"})

    @app.websocket("/api/ws")
    async def ws(socket: WebSocket):
        host_ok = socket.headers.get("host") in hosts
        origin = socket.headers.get("origin")
        if not host_ok or (origin is not None and origin not in origins) or socket.query_params.get("token") != token:
            await socket.close(code=1008)
            return
        await socket.accept()
        sockets.add(socket)
        try:
            await socket.send_json({"revision": document.revision})
            while True:
                await socket.receive_text()
        except WebSocketDisconnect:
            pass
        finally:
            sockets.discard(socket)

    app.state.document = document
    app.state.job = job
    return app


def _frame_png(scene, t: float, scale: float) -> bytes:
    """The frame of ``scene`` at ``t`` as PNG bytes, by the renderer of ``inbetweener render``."""
    import io

    from PIL import Image

    from ..render.raster import draw_frame

    buf = io.BytesIO()  # the fastest PNG compression: the same pixels, ~5x quicker than the default
    Image.fromarray(draw_frame(scene, t, scale)).save(buf, format="PNG", compress_level=1)
    return buf.getvalue()


def _silent_progress(total: int):
    """A progress bar that writes nowhere: the page reads how far it got."""
    import io

    from ..outputs.render import Progress

    return Progress(total, stream=io.StringIO())
