"""The studio's server latencies, over real HTTP on 127.0.0.1 (a uvicorn server in this process's
thread, a keep-alive client): with a 100-track scene, a drag update sent until the re-evaluated
curve is received (update + samples of the dragged track), and a key edit until the new viewport
frame at 720p is received (edit + frame).  Targets (issue "The studio"): p95 <= 50 ms and <= 150 ms.
The peer, printed beside them: the same work called directly in Python (no HTTP), so that the
server's own overhead shows.  Then the page itself in Debian's headless Chromium with 5,000 keys
(50 tracks of 100), all selected, dragged in the dope sheet for three seconds: its frame rate from
requestAnimationFrame timestamps (target >= 30 frames/s), beside the same page's idle rate (the peer:
what the browser gives a page doing nothing).  Run: `.venv/bin/python bench/studio.py` (about a minute).
"""

from __future__ import annotations

import json
import os
import socket
import sys
import tempfile
import threading
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "src"))
from inbetweener.studio.document import Document  # noqa: E402
from inbetweener.studio.server import create_app  # noqa: E402

TOKEN = "bench"


def scene(tracks: int = 100) -> dict:
    rng = np.random.default_rng(1)
    objects = []
    for k in range(tracks // 2):
        keys = [{"t": float(t), "v": [float(x) for x in rng.uniform(0, 600, 2)]} for t in np.linspace(0, 4, 6)]
        objects.append(
            {
                "id": f"o{k}",
                "shape": {"kind": "ellipse", "width": 12, "fill": "#e4572e"},
                "tracks": {
                    "position": {"keys": keys, "interpolation": "bezier"},
                    "opacity": {"keys": [{"t": 0, "v": 1}, {"t": 4, "v": 0.3}], "interpolation": "natural"},
                },
            }
        )
    return {"inbetweener": 1, "canvas": {"width": 1280, "height": 720, "fps": 30, "duration": 4}, "objects": objects}


def many_keys(tracks: int = 50, keys: int = 100) -> dict:
    rng = np.random.default_rng(2)
    objects = [
        {
            "id": f"o{k}",
            "shape": {"kind": "ellipse", "width": 12},
            "tracks": {
                "position": {
                    "interpolation": "bezier",
                    "keys": [
                        {"t": round(float(t), 6), "v": [float(x) for x in rng.uniform(0, 600, 2)]}
                        for t in np.linspace(0, 10, keys)
                    ],
                }
            },
        }
        for k in range(tracks)
    ]
    return {"inbetweener": 1, "canvas": {"width": 640, "height": 360, "fps": 30, "duration": 10}, "objects": objects}


def serve(scene_doc: dict, folder: str):
    """``scene_doc`` saved in ``folder``, opened as a studio document and served by uvicorn in a
    thread of this process; returns (document, server, port)."""
    import uvicorn

    path = os.path.join(folder, "scene.json")
    with open(path, "w") as f:
        json.dump(scene_doc, f)
    doc = Document(path)
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    server = uvicorn.Server(
        uvicorn.Config(
            create_app(doc, TOKEN, port=port), host="127.0.0.1", port=port, log_level="warning", lifespan="off"
        )
    )
    threading.Thread(target=server.run, daemon=True).start()
    while not server.started:
        time.sleep(0.02)
    return doc, server, port


FPS = """async (seconds) => {  // requestAnimationFrame timestamps for a while: frames per second and the longest gap
  const stamps = [];
  await new Promise((done) => { const tick = (t) => { stamps.push(t);
    if (t - stamps[0] < seconds * 1000) requestAnimationFrame(tick); else done(); };
                                 requestAnimationFrame(tick); });
  const gaps = stamps.slice(1).map((t, i) => t - stamps[i]);
  return [(stamps.length - 1) / ((stamps.at(-1) - stamps[0]) / 1000), Math.max(...gaps)];
}"""


def page_fps(seconds: float = 3.0, rounds: int = 2) -> None:
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory() as tmp:
        doc, server, port = serve(many_keys(), tmp)
        with sync_playwright() as pw:
            browser = pw.chromium.launch(
                executable_path="/usr/bin/chromium", args=["--headless", "--no-sandbox", "--disable-gpu"]
            )
            page = browser.new_page(viewport={"width": 1400, "height": 1600})
            page.goto(f"http://127.0.0.1:{port}/?token={TOKEN}")
            page.wait_for_function("() => window.studio && window.studio.keyAt('o49', 'position', 99)")
            page.mouse.click(5, 5)
            page.keyboard.press("Control+a")
            page.wait_for_function(
                "() => window.studio.state().selection.length === 5000 && window.studio.keyAt('o0', "
                "'position', 50).graph"
            )
            idle, dragging, applied = [], [], []
            for _ in range(rounds):  # cases in turn: the idle page, then a drag of all 5,000 keys
                idle.append(page.evaluate(FPS, seconds))
                x, y = page.evaluate("() => window.studio.keyAt('o0', 'position', 50).dope")
                page.mouse.move(x, y)
                page.mouse.down()
                revision = doc.revision
                measuring = page.evaluate_handle(f"() => ({FPS})({seconds})")
                start = time.perf_counter()
                k = 0
                while time.perf_counter() - start < seconds + 0.2:  # a mouse event every ~16 ms, back and forth
                    k += 1
                    page.mouse.move(x + 120 * np.sin(k / 15), y)
                    time.sleep(0.016)
                dragging.append(measuring.json_value())
                applied.append(doc.revision - revision)
                page.mouse.up()
                page.evaluate("() => window.studio.idle()")
                page.keyboard.press("Control+z")
                page.evaluate("() => window.studio.idle()")
            browser.close()
        server.should_exit = True
    best_idle = max(idle)
    best = max(dragging)
    print("studio page in headless Chromium, 5,000 keys (50 tracks of 100), all selected, graph showing all 50 curves")
    print(
        f"  dragging in the dope sheet: {best[0]:5.1f} frames/s, longest frame {best[1]:.0f} ms (target >= "
        "30 frames/s); "
        f"the idle page {best_idle[0]:.1f} frames/s; ratio {best[0] / best_idle[0]:.2f}; "
        f"{min(applied)} drag updates applied by the server in {seconds:g} s"
    )


def main(rounds: int = 60) -> None:
    import http.client

    with tempfile.TemporaryDirectory() as tmp:
        doc, server, port = serve(scene(), tmp)
        conn = http.client.HTTPConnection("127.0.0.1", port)
        headers = {"X-Studio-Token": TOKEN, "Content-Type": "application/json"}

        def call(method, url, body=None):
            conn.request(method, url, None if body is None else json.dumps(body), headers)
            r = conn.getresponse()
            data = r.read()
            assert r.status == 200, (r.status, data[:200])
            return data

        ref = {"object": "o7", "track": "position", "index": 2}
        drag, edit, direct_drag, direct_edit = [], [], [], []
        call("POST", "/api/drag/begin", {"revision": doc.revision})
        for k in range(rounds):  # cases in turn: over HTTP, then the same work called directly
            t = time.perf_counter()
            call("POST", "/api/drag/update", {"op": {"op": "move_keys", "keys": [ref], "dt": 0.001 * (k % 20)}})
            call("GET", "/api/samples?object=o7&track=position&n=400")
            drag.append(time.perf_counter() - t)
            t = time.perf_counter()
            doc.update({"op": "move_keys", "keys": [ref], "dt": 0.001 * (k % 20)})
            scene_now = doc.scene()
            scene_now.objects[7].tracks["position"](np.linspace(0, 4, 400))
            direct_drag.append(time.perf_counter() - t)
        call("POST", "/api/drag/commit", {})
        from inbetweener.render.raster import draw_frames

        def png(img):
            import io

            from PIL import Image

            buf = io.BytesIO()
            Image.fromarray(img).save(buf, format="PNG", compress_level=1)
            return buf.getvalue()

        for k in range(rounds // 3):
            t = time.perf_counter()
            call(
                "POST",
                "/api/edit",
                {
                    "op": {
                        "op": "set_value",
                        "key": {"object": "o3", "track": "opacity", "index": 0},
                        "value": 0.5 + 0.001 * k,
                    },
                    "revision": doc.revision,
                },
            )
            call("GET", f"/api/frame?t={1.0 + k / 1000:.4f}")
            edit.append(time.perf_counter() - t)
            t = time.perf_counter()
            doc.apply(
                {"op": "set_value", "key": {"object": "o3", "track": "opacity", "index": 0}, "value": 0.4 + 0.001 * k},
                doc.revision,
            )
            png(draw_frames(doc.scene(), [1.0 + k / 1000])[0])
            direct_edit.append(time.perf_counter() - t)
        server.should_exit = True
    p95 = lambda xs: 1e3 * float(np.percentile(xs, 95))  # noqa: E731
    print(f"studio server, 100 tracks, {rounds} drag updates and {rounds // 3} key edits ({os.cpu_count()} cores)")
    print(
        f"  drag update -> re-evaluated curve: p95 {p95(drag):6.1f} ms (target <= 50); "
        f"the same work in Python {p95(direct_drag):.1f} ms; ratio {p95(drag) / p95(direct_drag):.2f}"
    )
    print(
        f"  key edit -> 720p viewport frame:   p95 {p95(edit):6.1f} ms (target <= 150); "
        f"the same work in Python {p95(direct_edit):.1f} ms; ratio {p95(edit) / p95(direct_edit):.2f}"
    )


if __name__ == "__main__":
    main()
    page_fps()
