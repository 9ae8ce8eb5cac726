"""The studio's server: its security refusals, edits over HTTP (located errors, 409 on stale
revisions), curves sampled by the server's evaluator, frames by the renderer, and two pages that
see each other's edits — through FastAPI's test client, and a real server driven by Chromium."""

from __future__ import annotations

import io
import json
import socket
import threading
import time

import numpy as np
import pytest
from PIL import Image
from test_studio_document import SCENE, key

from inbetweener.cli import main
from inbetweener.scene import bake, load_scene
from inbetweener.studio.document import Document
from oracle import module

fastapi = module("fastapi")
from fastapi.testclient import TestClient  # noqa: E402

from inbetweener.studio.server import create_app  # noqa: E402

TOKEN = "t0ken"


@pytest.fixture
def served(tmp_path):
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(SCENE))
    (tmp_path / "secret.txt").write_text("inside the scene's folder")
    (tmp_path.parent / "outside.txt").write_text("outside")
    doc = Document(path)
    client = TestClient(create_app(doc, TOKEN, port=8765), base_url="http://127.0.0.1:8765")
    client.headers["X-Studio-Token"] = TOKEN
    return doc, client


def test_the_security_refusals(served):
    doc, client = served
    assert client.get("/api/state").status_code == 200
    assert client.get("/api/state", headers={"host": "evil.example:8765"}).status_code == 403  # DNS rebinding
    assert client.get("/api/state", headers={"X-Studio-Token": "wrong"}).status_code == 401
    edit = {"op": {"op": "set_value", "key": key(), "value": [1, 1]}, "revision": 0}
    r = client.post("/api/edit", json=edit, headers={"origin": "http://evil.example"})
    assert r.status_code == 403 and doc.revision == 0
    assert "access-control-allow-origin" not in {k.lower() for k in r.headers}
    for path in (
        "/static/%2e%2e/server.py",
        "/static/..%2Fserver.py",
        "/assets/%2e%2e/outside.txt",
        "/assets/..%252Foutside.txt",
        "/static/%5c..%5cserver.py",
    ):
        assert client.get(path).status_code == 404, path
    assert client.get("/assets/secret.txt").text == "inside the scene's folder"
    big = {"op": {"op": "set_value", "key": key(), "value": [0] * 600_000}, "revision": 0}
    assert client.post("/api/edit", json=big).status_code == 413
    with pytest.raises(Exception):
        with client.websocket_connect("/api/ws?token=" + TOKEN, headers={"origin": "http://evil.example"}) as ws:
            ws.receive_json()
    with pytest.raises(Exception):
        with client.websocket_connect("/api/ws?token=wrong") as ws:
            ws.receive_json()


def test_edits_over_http(served):
    doc, client = served
    r = client.post("/api/edit", json={"op": {"op": "set_value", "key": key(), "value": [80, 60]}, "revision": 0})
    assert r.status_code == 200 and r.json()["revision"] == 1
    r = client.post(
        "/api/edit", json={"op": {"op": "set_ease", "key": key("opacity", 0), "ease": "nonsense"}, "revision": 1}
    )
    assert r.status_code == 400 and "objects[0].tracks.opacity.keys[0].ease" in r.json()["error"]
    r = client.post("/api/edit", json={"op": {"op": "set_value", "key": key(), "value": [1, 1]}, "revision": 0})
    assert r.status_code == 409
    for phase, body in (
        ("begin", {"revision": 1}),
        ("update", {"op": {"op": "move_keys", "keys": [key()], "dt": 0.1}}),
        ("update", {"op": {"op": "move_keys", "keys": [key()], "dt": 0.2}}),
        ("commit", {}),
    ):
        assert client.post(f"/api/drag/{phase}", json=body).status_code == 200
    assert doc.state()["objects"]["ball"]["position"] == [0, pytest.approx(1.2), 2]
    assert client.post("/api/undo").json()["objects"]["ball"]["position"] == [0, 1, 2]  # the drag: one step
    assert client.post("/api/save", json={"revision": 0}).status_code == 409
    assert client.post("/api/save", json={"revision": doc.revision}).status_code == 200
    assert load_scene(doc.path).objects[0].tracks["position"]([1.0]).tolist() == [[80.0, 60.0]]


def test_curves_and_frames_come_from_the_evaluator_and_the_renderer(served, tmp_path, capsys):
    doc, client = served
    s = client.get("/api/samples", params={"object": "ball", "track": "position", "n": 50}).json()
    np.testing.assert_allclose(s["values"], bake(doc.scene(), s["times"])["objects"]["ball"]["position"])
    png = client.get("/api/frame", params={"t": 1.0}).content
    assert main(["render", str(doc.path), "--frame", "30", "-o", str(tmp_path / "f30.png")]) == 0
    capsys.readouterr()
    ours = np.asarray(Image.open(io.BytesIO(png)))
    np.testing.assert_array_equal(ours, np.asarray(Image.open(tmp_path / "f30.png")))


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def live(tmp_path):
    import uvicorn

    path = tmp_path / "scene.json"
    path.write_text(json.dumps(SCENE))
    doc = Document(path)
    port = _free_port()
    server = uvicorn.Server(
        uvicorn.Config(create_app(doc, TOKEN, port=port), host="127.0.0.1", port=port, log_level="warning")
    )
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    while not server.started:
        time.sleep(0.02)
    yield doc, port
    server.should_exit = True
    thread.join(10)


@pytest.mark.slow
@pytest.mark.chromium
def test_two_pages_share_one_document_and_the_viewport_is_the_renderers(chromium_page, live, tmp_path, capsys):
    doc, port = live
    browser = chromium_page.context.browser
    pages, errors, hosts, pushed = [browser.new_page(), browser.new_page()], [], set(), []
    for page in pages:
        page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
        page.on("request", lambda r: hosts.add(r.url.split("/")[2]))
    pages[1].on("websocket", lambda ws: ws.on("framereceived", lambda f: pushed.append(json.loads(f))))
    for page in pages:
        page.goto(f"http://127.0.0.1:{port}/?token={TOKEN}")
        page.wait_for_function("() => window.studio && window.studio.state().objects.ball")
    a, b = pages
    r = a.evaluate(
        """async (token) => (await fetch('/api/edit', {method: 'POST', headers: {'X-Studio-Token': token,
        'Content-Type': 'application/json'}, body: JSON.stringify({op: {op: 'set_value', key: {object: 'ball', track:
        'opacity', index: 0}, value: 0.5}, revision: 0})})).status""",
        TOKEN,
    )
    assert r == 200
    b.wait_for_function("() => window.studio.state().revision === 1", timeout=5000)
    assert {"revision": 1} in pushed  # the other tab was told at once, over its socket, not by a poll
    # scrub to frame 30: the viewport shows what `inbetweener render --frame 30` draws
    b.evaluate("() => window.studio.seek(1.0)")
    b.wait_for_function(
        "() => document.getElementById('viewport').src.includes('t=1.000000') && "
        "document.getElementById('viewport').complete"
    )
    shown = b.evaluate("""async () => { const img = document.getElementById('viewport');
        const c = new OffscreenCanvas(img.naturalWidth, img.naturalHeight); const g = c.getContext('2d');
        g.drawImage(img, 0, 0); return Array.from(g.getImageData(0, 0, c.width, c.height).data); }""")
    doc.save(doc.revision)
    assert main(["render", str(doc.path), "--frame", "30", "-o", str(tmp_path / "f30.png")]) == 0
    capsys.readouterr()
    want = np.asarray(Image.open(tmp_path / "f30.png").convert("RGBA"))
    got = np.asarray(shown, np.uint8).reshape(want.shape)
    assert np.abs(got.astype(int) - want).max() <= 1
    for page in pages:
        page.close()
    assert errors == [] and hosts == {f"127.0.0.1:{port}"}


def test_the_studio_command_prints_its_url_and_stops_cleanly_on_ctrl_c(tmp_path):
    import signal
    import subprocess
    import sys
    import urllib.request

    path = tmp_path / "scene.json"
    path.write_text(json.dumps(SCENE))
    port = _free_port()
    proc = subprocess.Popen(
        [sys.executable, "-m", "inbetweener.cli", "studio", str(path), "--port", str(port), "--no-browser"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        line = proc.stdout.readline()
        assert f"http://127.0.0.1:{port}/?token=" in line
        token = line.split("token=")[1].split()[0]
        for _ in range(100):
            try:
                request = urllib.request.Request(
                    f"http://127.0.0.1:{port}/api/state", headers={"X-Studio-Token": token}
                )
                state = json.loads(urllib.request.urlopen(request, timeout=2).read())
                break
            except OSError:
                time.sleep(0.05)
        assert state["revision"] == 0 and "ball" in state["objects"]
    finally:
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=20)
    assert proc.returncode == 0 and "the studio stopped" in out and "Traceback" not in err, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["scene.json"]


@pytest.mark.slow
@pytest.mark.chromium
def test_box_select_and_drag_keys_by_ten_frames_in_the_dope_sheet(chromium_page, live):
    doc, port = live
    page = chromium_page.context.browser.new_page()
    errors = []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.goto(f"http://127.0.0.1:{port}/?token={TOKEN}")
    page.wait_for_function(
        "() => window.studio && window.studio.keyAt('ball', 'position', 2)"
        " && document.getElementById('viewport').complete"
    )
    a, b = (page.evaluate(f"() => window.studio.keyAt('ball', 'position', {i}).dope") for i in (1, 2))
    # a box around the last two keys of ball.position (and nothing else on that row)
    page.mouse.move(a[0] - 8, a[1] - 9)
    page.mouse.down()
    page.mouse.move(b[0] + 8, b[1] + 9, steps=5)
    page.mouse.up()
    assert page.evaluate("() => window.studio.state().selection") == [
        {"object": "ball", "track": "position", "index": 1},
        {"object": "ball", "track": "position", "index": 2},
    ]
    frame = page.evaluate(
        "() => { const a = window.studio.keyAt('ball', 'position', 1).dope[0];"
        " return (window.studio.keyAt('ball', 'position', 2).dope[0] - a) / 30; }"
    )  # px per frame
    page.mouse.move(a[0], a[1])
    page.mouse.down()
    page.mouse.move(a[0] + 10 * frame + 0.3 * frame, a[1], steps=12)  # a little past 10 frames: snapped back
    page.mouse.up()
    page.evaluate("() => window.studio.idle()")
    page.wait_for_function("() => window.studio.state().objects.ball.position[1] > 1.2")
    assert doc.state()["objects"]["ball"]["position"] == [0, pytest.approx(1 + 10 / 30), pytest.approx(2 + 10 / 30)]
    page.keyboard.press("Control+s")
    page.evaluate("() => window.studio.idle()")
    page.wait_for_function("() => !document.getElementById('status').textContent.includes('unsaved')")
    saved = json.loads(doc.path.read_text())["objects"][0]["tracks"]["position"]["keys"]
    assert [k["t"] for k in saved] == [0, pytest.approx(1 + 1 / 3), pytest.approx(2 + 1 / 3)]
    # the whole drag was one undo step
    page.keyboard.press("Control+z")
    page.evaluate("() => window.studio.idle()")
    page.wait_for_function("() => window.studio.state().objects.ball.position[1] === 1")
    # Escape during a drag leaves no trace
    revision = doc.revision
    page.keyboard.press("Control+a")
    c = page.evaluate("() => window.studio.keyAt('ball', 'opacity', 1).dope")
    page.mouse.move(c[0], c[1])
    page.mouse.down()
    page.mouse.move(c[0] - 5 * frame, c[1], steps=4)
    page.keyboard.press("Escape")
    page.mouse.up()
    page.evaluate("() => window.studio.idle()")
    assert doc.state()["objects"]["ball"]["position"] == [0, 1, 2] and len(doc._undo) == 0 and doc.revision > revision
    page.close()
    assert errors == []


def test_the_studio_command_refuses_a_bad_port_a_busy_one_and_a_missing_folder(tmp_path, capsys):
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(SCENE))
    assert main(["studio", str(path), "--port", "99999", "--no-browser"]) == 2
    assert "a port is a whole number from 1 to 65535, got '99999'" in capsys.readouterr().err
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        assert main(["studio", str(path), "--port", str(port), "--no-browser"]) == 2
    err = capsys.readouterr().err
    assert (
        f"cannot listen on 127.0.0.1:{port} (Address already in use): give another --port" in err
        and err.count("\n") == 1
    )
    assert main(["studio", str(tmp_path / "nowhere" / "new.json"), "--no-browser"]) == 2
    assert "its folder does not exist" in capsys.readouterr().err
