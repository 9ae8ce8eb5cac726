"""The studio: a scene edited in the browser."""

from __future__ import annotations

import os
import sys
from pathlib import Path

from ..errors import InputError
from .options import port


def _cmd_studio(args) -> int:
    import secrets

    from ..studio.document import Document

    try:
        import uvicorn

        from ..studio.server import create_app
    except ImportError:
        raise InputError("the studio needs FastAPI and uvicorn: pip install 'inbetweener[studio]'") from None
    if args.host not in ("127.0.0.1", "localhost"):
        print(
            f"inbetweener: warning: the studio listens on {args.host}: anyone who can reach it and has the token "
            "can write files in the scene's folder",
            file=sys.stderr,
        )
    if not Path(args.scene).resolve().parent.is_dir():
        raise InputError("its folder does not exist: the studio saves the scene there", file=args.scene)
    document = Document(args.scene)
    import socket

    try:  # bound here, so that a port in use is one line, before anything is printed or opened
        listening = socket.create_server((args.host, args.port))
    except OSError as e:
        why = os.strerror(e.errno) if e.errno else str(e)
        raise InputError(f"cannot listen on {args.host}:{args.port} ({why}): give another --port", "port") from None
    token = secrets.token_urlsafe(24)
    url = f"http://{args.host}:{args.port}/?token={token}"
    print(f"the studio edits {args.scene} at {url}  (Ctrl+C stops it)", flush=True)
    if not args.no_browser:
        import webbrowser

        webbrowser.open(url)
    # the app needs no lifespan events; without them Ctrl+C ends the server without a traceback
    config = uvicorn.Config(create_app(document, token, args.host, args.port), log_level="warning", lifespan="off")
    try:
        uvicorn.Server(config).run(sockets=[listening])
    except KeyboardInterrupt:
        pass
    finally:
        listening.close()
    print("the studio stopped" + (" (unsaved edits were not written)" if document.dirty else ""))
    return 0


def _studio_parser(sub) -> None:
    st = sub.add_parser(
        "studio",
        help="edit a scene in the browser: viewport, dope sheet, graph editor, inspector",
        description="Serve SCENE to a browser page: frames by the renderer, edits as operations on the "
        "document Python owns (needs inbetweener[studio]).",
    )
    st.add_argument("scene")
    st.add_argument("--port", type=port, default=8765, help="the port to listen on (default 8765)")
    st.add_argument(
        "--host", default="127.0.0.1", help="the address to listen on (default 127.0.0.1: this machine only)"
    )
    st.add_argument("--no-browser", action="store_true", help="do not open the page")
    st.set_defaults(func=_cmd_studio)


PARSERS = {"studio": _studio_parser}
