"""The studio's page in Debian's headless Chromium, driven as an animator would: the graph editor's
handles (the curve follows before the mouse is released, and the saved file bakes to what the graph
showed), handle types against their definitions, easings, undo of a long drag, copy and paste,
zoom, path points, the file changed on disk, stale and interrupted saves, the play range, and a
render from the page against the command line's."""

from __future__ import annotations

import json
import os
import threading
import time

import numpy as np
import pytest
from test_studio_document import SCENE

from inbetweener.cli import main
from inbetweener.scene import bake, load_scene
from oracle import module

module("fastapi")
pytestmark = [pytest.mark.chromium, pytest.mark.slow]

from test_studio_server import TOKEN, _free_port  # noqa: E402

from inbetweener.studio.document import Document  # noqa: E402
from inbetweener.studio.server import create_app  # noqa: E402


@pytest.fixture
def studio(chromium_page, tmp_path):
    """open(scene) -> (document, page): a real server on 127.0.0.1 and a page on it; at the end, the
    page must have logged no error and asked no other host for anything."""
    import uvicorn

    opened = []

    def open_(scene=SCENE, width=1400, height=1000):
        path = tmp_path / "scene.json"
        path.write_text(json.dumps(scene))
        doc = Document(path)
        port = _free_port()
        server = uvicorn.Server(
            uvicorn.Config(create_app(doc, TOKEN, port=port), host="127.0.0.1", port=port, log_level="warning")
        )
        threading.Thread(target=server.run, daemon=True).start()
        while not server.started:
            time.sleep(0.02)
        page = chromium_page.context.browser.new_page(viewport={"width": width, "height": height})
        errors, hosts = [], set()
        page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.on("request", lambda r: hosts.add(r.url.split("/")[2]))
        page.goto(f"http://127.0.0.1:{port}/?token={TOKEN}")
        page.wait_for_function(
            "() => window.studio && Object.keys(window.studio.state().objects).length"
            " && document.getElementById('viewport').complete && document.getElementById('viewport').naturalWidth > 0"
        )
        opened.append((server, page, errors, hosts, port))
        return doc, page

    yield open_
    for server, page, errors, hosts, port in opened:
        page.close()
        server.should_exit = True
        assert hosts <= {f"127.0.0.1:{port}"}
        assert [e for e in errors if "409" not in e and "400" not in e] == []  # refusals the tests provoke


def settle(page):
    page.evaluate("() => window.studio.idle()")


def select(page, *keys):
    page.evaluate("(keys) => window.studio.select(keys)", [{"object": o, "track": t, "index": i} for o, t, i in keys])
    page.wait_for_function("(k) => window.studio.keyAt(k[0], k[1], k[2]).graph", arg=list(keys[0]))


def curve(page, track="position", obj="ball"):
    return page.evaluate("(a) => window.studio.curve(a[0], a[1])", [obj, track])


def drag(page, start, end, steps=10, release=True, keys=()):
    page.mouse.move(*start)
    page.mouse.down()
    for k in keys:
        page.keyboard.down(k)
    page.mouse.move(*end, steps=steps)
    if release:
        page.mouse.up()
        for k in keys:
            page.keyboard.up(k)
        settle(page)


def handles(page, index, track="position", obj="ball"):
    """(left, key, right) points of a key from the server's samples, per component: (dim, 3, 2)."""
    c = curve(page, track, obj)
    h, kv = c["handles"], np.atleast_2d(np.asarray(c["key_values"], float).T).T
    lx, ly, rx, ry = (
        np.atleast_2d(np.asarray(a, float).T).T[index]
        for a in (h["left"][0], h["left"][1], h["right"][0], h["right"][1])
    )
    key = np.c_[np.full_like(kv[index], c["keys"][index]), kv[index]]
    return np.stack([np.c_[lx, ly], key, np.c_[rx, ry]], axis=1)


def collinear(points) -> bool:
    (ax, ay), (bx, by), (cx, cy) = points
    return abs((bx - ax) * (cy - by) - (by - ay) * (cx - bx)) <= 1e-6 * max(1.0, np.hypot(cx - ax, cy - ay)) ** 2


def test_dragging_a_bezier_handle_updates_the_curve_before_release_and_saves_what_the_graph_showed(studio):
    doc, page = studio()
    select(page, ("ball", "position", 1))
    before = curve(page)
    start = page.evaluate("() => window.studio.handleAt('ball', 'position', 1, 'right', 0)")
    drag(page, start, (start[0] + 40, start[1] - 60), steps=8, release=False)
    # the mouse is still down: the server's re-evaluated curve has already arrived
    page.wait_for_function("(r) => window.studio.curve('ball', 'position').revision > r", arg=before["revision"])
    during = curve(page)
    assert not np.allclose(during["values"], before["values"])
    page.mouse.up()
    settle(page)
    page.wait_for_function(
        "(r) => window.studio.curve('ball', 'position').revision === window.studio.state().revision",
        arg=before["revision"],
    )
    shown = curve(page)
    # an auto-clamped handle dragged becomes aligned, both sides, as in Blender: the handles stay collinear
    spec = doc.doc["objects"][0]["tracks"]["position"]["keys"][1]["handles"]
    assert spec["left"]["type"] == spec["right"]["type"] == "aligned"
    assert all(collinear(p) for p in handles(page, 1))
    page.keyboard.press("Control+s")
    settle(page)
    saved = bake(load_scene(doc.path), shown["times"])["objects"]["ball"]["position"]
    np.testing.assert_allclose(shown["values"], saved, rtol=0, atol=1e-9)
    # now the other handle of the aligned pair: the first turns to stay opposite it
    other = page.evaluate("() => window.studio.handleAt('ball', 'position', 1, 'left', 1)")
    drag(page, other, (other[0] - 30, other[1] + 40), steps=6)
    page.wait_for_function("() => window.studio.curve('ball', 'position').revision === window.studio.state().revision")
    assert all(collinear(p) for p in handles(page, 1))


def _pick(page, name, value):
    page.select_option(f"#inspector select[name={name}]", value)
    settle(page)
    page.wait_for_function(
        "() => window.studio.curve('ball', 'position') && "
        "window.studio.curve('ball', 'position').revision === window.studio.state().revision"
    )


def test_handle_types_auto_clamped_never_overshoots_auto_does_vector_is_straight(studio):
    scene = json.loads(json.dumps(SCENE))
    scene["objects"][0]["tracks"]["position"]["keys"] = [
        {"t": 0, "v": [0, 0]},
        {"t": 1, "v": [100, 90]},
        {"t": 1.5, "v": [104, 60]},
        {"t": 2, "v": [0, 0]},
    ]
    doc, page = studio(scene)
    select(page, ("ball", "position", 1))

    def overshoot():
        c = curve(page)
        t, v = np.asarray(c["times"]), np.asarray(c["values"])
        worst = 0.0
        for a, b, va, vb in zip(c["keys"], c["keys"][1:], c["key_values"], c["key_values"][1:]):
            inside = (t >= a) & (t <= b)
            lo, hi = np.minimum(va, vb), np.maximum(va, vb)
            worst = max(worst, float(np.max(np.maximum(v[inside] - hi, lo - v[inside]))))
        return worst

    assert overshoot() <= 1e-9  # the default, auto-clamped
    _pick(page, "handle-left", "auto")
    _pick(page, "handle-right", "auto")
    assert overshoot() > 0.5  # plain auto handles do overshoot here (so the check above can fail)
    _pick(page, "handle-right", "vector")
    select(page, ("ball", "position", 2))
    _pick(page, "handle-left", "vector")
    c = curve(page)
    t, v = np.asarray(c["times"]), np.asarray(c["values"])
    inside = (t >= 1) & (t <= 1.5)
    u = (t[inside] - 1) / 0.5
    np.testing.assert_allclose(
        v[inside], np.outer(1 - u, [100, 90]) + np.outer(u, [104, 60]), atol=1e-6
    )  # a straight segment
    assert doc.doc["objects"][0]["tracks"]["position"]["keys"][2]["handles"]["left"]["type"] == "vector"


def test_an_easing_preset_and_a_css_string_with_its_error_inline(studio):
    doc, page = studio()
    select(page, ("ball", "opacity", 0))
    page.select_option("#inspector select[name=ease]", "quad-in-out")
    settle(page)
    page.wait_for_function("() => window.studio.curve('ball', 'opacity').revision === window.studio.state().revision")
    c = curve(page, "opacity")
    x = np.asarray(c["times"]) / 2
    quad = np.where(x < 0.5, 2 * x * x, 1 - 2 * (1 - x) ** 2)  # Penner's easeInOutQuad
    np.testing.assert_allclose(c["values"], 1 - quad, atol=1e-9)
    revision = doc.revision
    page.fill("#inspector input[name=ease-text]", "cubic-bezier(2, 0, 0, 1)")
    page.press("#inspector input[name=ease-text]", "Enter")
    settle(page)
    page.wait_for_function(
        "() => document.getElementById('ease-error').textContent.includes('x1 = 2.0 is outside [0, 1]')"
    )
    assert doc.revision == revision and doc.doc["objects"][0]["tracks"]["opacity"]["keys"][0]["ease"] == "quad-in-out"
    page.fill("#inspector input[name=ease-text]", "steps(4, jump-end)")
    page.press("#inspector input[name=ease-text]", "Enter")
    settle(page)
    page.wait_for_function("() => window.studio.curve('ball', 'opacity').revision === window.studio.state().revision")
    c = curve(page, "opacity")
    np.testing.assert_allclose(c["values"][:-1], 1 - np.floor(np.asarray(c["times"][:-1]) / 2 * 4) / 4, atol=1e-9)


def test_a_50_move_drag_undoes_in_one_step_and_redoes(studio):
    doc, page = studio()
    a = page.evaluate("() => window.studio.keyAt('ball', 'position', 1).dope")
    b = page.evaluate("() => window.studio.keyAt('ball', 'position', 2).dope")
    page.mouse.click(*a)
    frame = (b[0] - a[0]) / 30
    drag(page, a, (a[0] + 5 * frame, a[1]), steps=50)
    page.wait_for_function("() => window.studio.state().objects.ball.position[1] > 1.1")
    assert doc.state()["objects"]["ball"]["position"] == [0, pytest.approx(1 + 5 / 30), 2]
    page.keyboard.press("Control+z")
    settle(page)
    page.wait_for_function("() => window.studio.state().objects.ball.position[1] === 1")
    page.keyboard.press("Control+Shift+z")
    settle(page)
    page.wait_for_function("() => window.studio.state().objects.ball.position[1] > 1.1")
    assert doc.state()["objects"]["ball"]["position"] == [0, pytest.approx(1 + 5 / 30), 2]


def test_copy_paste_keeps_spacing_delete_zoom_and_frame_all(studio):
    doc, page = studio()
    a = page.evaluate("() => window.studio.keyAt('ball', 'position', 1).dope")
    b = page.evaluate("() => window.studio.keyAt('ball', 'position', 2).dope")
    page.mouse.click(*a)
    page.keyboard.down("Shift")
    page.mouse.click(*b)
    page.keyboard.up("Shift")
    page.keyboard.press("Control+c")
    page.evaluate("() => window.studio.seek(0.25)")
    page.keyboard.press("Control+v")
    settle(page)
    page.wait_for_function("() => window.studio.state().objects.ball.position.length === 5")
    keys = doc.doc["objects"][0]["tracks"]["position"]["keys"]
    assert [k["t"] for k in keys] == [0, 0.25, 1, 1.25, 2]  # the pair's spacing, from the playhead
    assert [keys[1]["v"], keys[3]["v"]] == [[100, 50], [150, 20]]
    # the pasted keys are the selection (picked again once the page has the new document)
    page.wait_for_function("() => JSON.stringify(window.studio.state().selection.map((s) => s.index)) === '[1,3]'")
    page.keyboard.press("Delete")
    settle(page)
    page.wait_for_function("() => window.studio.state().objects.ball.position.length === 3")
    assert [k["t"] for k in doc.doc["objects"][0]["tracks"]["position"]["keys"]] == [0, 1, 2]
    # I: a key at the playhead on the selected keys' tracks, on the curve (the bake there is unchanged)
    page.mouse.click(*page.evaluate("() => window.studio.keyAt('ball', 'opacity', 0).dope"))
    page.evaluate("() => window.studio.seek(0.5)")
    was = bake(doc.scene(), [0.5])["objects"]["ball"]
    page.keyboard.press("i")
    settle(page)
    assert doc.state()["objects"]["ball"]["opacity"] == [0, 0.5, 2]
    assert bake(doc.scene(), [0.5])["objects"]["ball"] == was
    assert page.evaluate("() => window.studio.state().selection") == [
        {"object": "ball", "track": "opacity", "index": 1}
    ]
    # Ctrl+wheel zooms about the cursor: the key under it stays put, the others move
    a = page.evaluate("() => window.studio.keyAt('ball', 'position', 1).dope")
    b = page.evaluate("() => window.studio.keyAt('ball', 'position', 2).dope")
    page.mouse.move(*a)
    page.keyboard.down("Control")
    page.mouse.wheel(0, -300)
    page.keyboard.up("Control")
    page.wait_for_function("(x) => Math.abs(window.studio.keyAt('ball', 'position', 2).dope[0] - x) > 20", arg=b[0])
    assert page.evaluate("() => window.studio.keyAt('ball', 'position', 1).dope")[0] == pytest.approx(a[0], abs=0.6)
    assert page.evaluate("() => window.studio.view().t1 - window.studio.view().t0") < 2
    page.keyboard.press("Home")  # frame all: every key in view, a little room either side
    view = page.evaluate("() => window.studio.view()")
    assert view["t0"] < 0 < 2 < view["t1"] < 2.3


def test_dragging_a_path_point_on_the_viewport(studio):
    doc, page = studio()
    page.wait_for_function("() => window.studio.pathPointAt('box', 1)")
    p = page.evaluate("() => window.studio.pathPointAt('box', 1)")
    # canvas units to screen pixels as the overlay maps them (an image's naturalWidth is 0 until its first frame)
    scale = page.evaluate(
        "() => { const s = document.getElementById('paths');"
        " return s.getBoundingClientRect().width / s.viewBox.baseVal.width; }"
    )
    drag(page, p, (p[0] + 20 * scale, p[1] + 30 * scale), steps=5)
    page.wait_for_function("() => window.studio.state().revision > 0")
    assert doc.doc["objects"][1]["path"]["points"][1] == [pytest.approx(70, abs=0.05), pytest.approx(80, abs=0.05)]
    assert len(doc._undo) == 1
    page.wait_for_function("() => { const p = window.studio.pathPointAt('box', 1); return p !== null; }")
    moved = page.evaluate("() => window.studio.pathPointAt('box', 1)")
    assert moved == [pytest.approx(p[0] + 20 * scale, abs=1), pytest.approx(p[1] + 30 * scale, abs=1)]


def test_the_file_changed_on_disk_stale_and_interrupted_saves(studio, monkeypatch):
    doc, page = studio()
    other = json.loads(json.dumps(SCENE))
    other["objects"][0]["tracks"]["opacity"]["keys"][1]["v"] = 0.5
    doc.path.write_text(json.dumps(other))  # no unsaved edits: the page shows the file's version
    page.wait_for_function(
        "() => document.getElementById('status').textContent.includes('reloaded from disk')", timeout=5000
    )
    assert doc.doc["objects"][0]["tracks"]["opacity"]["keys"][1]["v"] == 0.5
    assert page.evaluate("() => document.getElementById('banner').hidden")
    select(page, ("ball", "opacity", 0))
    page.fill("#inspector input[name=value]", "0.75")
    page.press("#inspector input[name=value]", "Enter")
    settle(page)
    page.wait_for_function("() => document.getElementById('status').textContent.includes('unsaved')")
    other["objects"][0]["tracks"]["opacity"]["keys"][1]["v"] = 0.25
    doc.path.write_text(json.dumps(other))  # with unsaved edits: a banner, both versions kept
    page.wait_for_function("() => !document.getElementById('banner').hidden", timeout=5000)
    page.keyboard.press("Control+s")
    settle(page)
    page.wait_for_function("() => document.getElementById('status').textContent.includes('409: ')")
    assert json.loads(doc.path.read_text())["objects"][0]["tracks"]["opacity"]["keys"][1]["v"] == 0.25
    # a save based on a revision the page no longer has: 409
    stale = page.evaluate(
        """async (token) => (await fetch('/api/save', {method: 'POST', headers: {'X-Studio-Token': token,
        'Content-Type': 'application/json'}, body: JSON.stringify({revision: 0})})).status""",
        TOKEN,
    )
    assert stale == 409
    page.click("#keep-mine")
    page.wait_for_function("() => document.getElementById('banner').hidden", timeout=5000)
    # the machine stops just before the rename: the file on disk is untouched, the edits still unsaved
    on_disk = doc.path.read_bytes()

    def interrupted(src, dst):
        raise OSError(5, "Input/output error")

    monkeypatch.setattr(os, "replace", interrupted)
    page.keyboard.press("Control+s")
    settle(page)
    page.wait_for_function("() => document.getElementById('status').textContent.includes('cannot write')")
    monkeypatch.undo()
    assert doc.path.read_bytes() == on_disk and doc.dirty
    assert not [p for p in doc.path.parent.iterdir() if ".inb" in p.name]
    page.keyboard.press("Control+s")
    settle(page)
    page.wait_for_function("() => !document.getElementById('status').textContent.includes('unsaved')")
    assert json.loads(doc.path.read_text())["objects"][0]["tracks"]["opacity"]["keys"][0]["v"] == 0.75


def test_play_stops_at_the_end_of_the_play_range_without_loop(studio):
    doc, page = studio()
    page.fill("#range-in", "10")
    page.fill("#range-out", "20")
    page.uncheck("#loop")
    page.evaluate("() => window.studio.seek(10 / 30)")
    page.keyboard.press("Space")
    page.wait_for_function(
        "() => document.getElementById('play').textContent === '▶' && window.studio.state().playhead > 0.6",
        timeout=5000,
    )
    assert page.evaluate("() => window.studio.state().playhead") == pytest.approx(20 / 30)


def test_a_render_from_the_page_is_the_command_lines(studio, tmp_path, capsys):
    import av

    doc, page = studio()
    page.click("#render")
    page.wait_for_function("() => !document.getElementById('film').hidden", timeout=60_000)
    assert page.evaluate("() => document.getElementById('render-progress').value") == 60
    href = page.evaluate("() => document.getElementById('film').getAttribute('href')")
    assert href == "/assets/scene.mp4"
    assert page.evaluate("async (h) => (await fetch(h)).status", href) == 200
    assert main(["render", str(doc.path), "-o", str(tmp_path / "cli.mp4")]) == 0
    capsys.readouterr()

    def frames(path):
        with av.open(str(path)) as f:
            return [fr.to_ndarray(format="rgb24") for fr in f.decode(video=0)]

    ours, theirs = frames(doc.path.with_suffix(".mp4")), frames(tmp_path / "cli.mp4")
    assert len(ours) == len(theirs) == 60
    assert all(np.array_equal(a, b) for a, b in zip(ours, theirs))


def test_the_readme_screenshot_of_the_studio_editing_the_falling_leaves(studio):
    """docs/studio.png is this test's picture: rewritten whenever the studio looks different."""
    import io
    from pathlib import Path

    from PIL import Image

    from inbetweener.demos.falling import falling_scene
    from inbetweener.scene.io import dump

    doc, page = studio(dump(falling_scene("leaves", count=8, seed=3, duration=4)), width=1400, height=1240)
    assert "path.speed" in page.evaluate("() => window.studio.state().objects.leaf0")
    page.evaluate("() => window.studio.seek(1.5)")
    select(page, ("leaf0", "path.speed", 3), ("leaf0", "orientation", 3))
    page.wait_for_function(
        "() => document.getElementById('viewport').src.includes('t=1.500000') && "
        "document.getElementById('viewport').complete"
    )
    c = curve(page, "path.speed", "leaf0")
    assert c["values"][0] == 0 and np.all(np.diff(c["values"]) > 0)  # a leaf's way along its path only grows
    shot = Path(__file__).resolve().parents[2] / "docs" / "studio.png"
    new = np.asarray(Image.open(io.BytesIO(page.screenshot())).convert("RGB"), dtype=float)
    assert new.shape == (1240, 1400, 3) and new[60:400, 20:900].std() > 10  # the viewport shows the film, not a blank
    old = np.asarray(Image.open(shot).convert("RGB"), dtype=float) if shot.exists() else None
    if old is None or old.shape != new.shape or np.abs(old - new).mean() > 1.0:
        Image.fromarray(new.astype(np.uint8)).save(shot, optimize=True)


INSPECTED = {
    "inbetweener": 1,
    "canvas": {"width": 160, "height": 90, "fps": 30, "duration": 2},
    "camera": {"position": [0, 0, 400], "look_at": [0, 0, 0], "fov": 40},
    "objects": [
        {
            "id": "card",
            "shape": {"kind": "rect", "width": 40, "height": 30, "fill": "#3366cc"},
            "tracks": {
                "fill": {"keys": [{"t": 0, "v": "#ff0000"}, {"t": 2, "v": "#0000ff"}]},
                "orientation": {"keys": [{"t": 0, "euler": [0, 0, 0]}, {"t": 2, "euler": [0, 90, 0]}]},
            },
        }
    ],
}


def test_the_inspector_edits_a_color_euler_angles_and_shape_fields_and_autosaves(studio):
    doc, page = studio(INSPECTED)
    card = lambda: doc.doc["objects"][0]  # noqa: E731
    select(page, ("card", "fill", 1))
    page.fill("#inspector input[name=color]", "#00ff80")  # the color picker
    settle(page)
    page.wait_for_function("() => window.studio.state().revision === 1")
    assert card()["tracks"]["fill"]["keys"][1]["v"] == "#00ff80"
    np.testing.assert_allclose(bake(doc.scene(), [2.0])["objects"]["card"]["fill"][0][:3], [0, 1, 128 / 255], atol=1e-6)
    page.fill("#inspector input[name=shape-width]", "55")
    page.press("#inspector input[name=shape-width]", "Enter")
    settle(page)
    page.wait_for_function("() => window.studio.state().revision === 2")
    assert card()["shape"]["width"] == 55
    select(page, ("card", "orientation", 1))
    assert page.evaluate("() => document.getElementById('inspector').textContent").count("Euler angles (deg")
    page.fill("#inspector input[name=euler-1]", "45")
    page.press("#inspector input[name=euler-1]", "Enter")
    settle(page)
    page.wait_for_function("() => window.studio.state().revision === 3")
    assert card()["tracks"]["orientation"]["keys"][1]["euler"] == [0, 45, 0]
    assert not page.evaluate("() => document.querySelector('#inspector select[name=handle-left]')")  # no Bézier here
    # autosave: off by default; ticked, an edit is on disk a second later
    assert doc.dirty and not page.evaluate("() => document.getElementById('autosave').checked")
    page.check("#autosave")
    page.fill("#inspector input[name=time]", "1.5")
    page.press("#inspector input[name=time]", "Enter")
    settle(page)
    page.wait_for_function("() => !document.getElementById('status').textContent.includes('unsaved')", timeout=5000)
    assert [k["t"] for k in json.loads(doc.path.read_text())["objects"][0]["tracks"]["orientation"]["keys"]] == [0, 1.5]


def test_scrubbing_updates_the_viewport_while_dragging_and_undo_survives_a_reload(studio):
    doc, page = studio()
    box = page.evaluate(
        "() => { const r = document.getElementById('timeline').getBoundingClientRect();"
        " return [r.left, r.top + r.height / 2, r.width]; }"
    )
    page.mouse.move(box[0] + 8, box[1])
    page.mouse.down()
    seen = set()
    for k in range(1, 6):
        page.mouse.move(box[0] + 8 + k * box[2] / 8, box[1])
        page.wait_for_function(
            "(s) => !s.includes(document.getElementById('viewport').getAttribute('src'))", arg=list(seen)
        )
        seen.add(page.evaluate("() => document.getElementById('viewport').getAttribute('src')"))
    page.mouse.up()
    assert len(seen) == 5  # a new frame for each position of the thumb, before it was let go
    page.evaluate(
        """async (token) => fetch('/api/edit', {method: 'POST', headers: {'X-Studio-Token': token, 'Content-Type':
        'application/json'}, body: JSON.stringify({op: {op: 'set_value',
        key: {object: 'ball', track: 'opacity', index: 0}, value: 0.3}, revision: 0})})""",
        TOKEN,
    )
    page.reload()
    page.wait_for_function("() => window.studio && window.studio.state().revision === 1")
    page.mouse.click(5, 5)
    page.keyboard.press("Control+z")  # the history is the server's: the reloaded page undoes the edit
    settle(page)
    page.wait_for_function("() => window.studio.state().revision === 2")
    assert doc.doc["objects"][0]["tracks"]["opacity"]["keys"][0]["v"] == 1


def test_dragging_a_key_in_the_graph_and_the_interpolation_of_one_segment(studio):
    doc, page = studio()
    select(page, ("ball", "opacity", 1))
    page.wait_for_function("() => window.studio.keyAt('ball', 'opacity', 1).graph")
    g = page.evaluate("() => window.studio.keyAt('ball', 'opacity', 1).graph")
    top = page.evaluate("() => window.studio.keyAt('ball', 'opacity', 0).graph")  # the key at 1, the other at 0
    per_frame = (
        page.evaluate(
            "() => window.studio.keyAt('ball', 'opacity', 1).dope[0] - window.studio.keyAt('ball', "
            "'opacity', 0).dope[0]"
        )
        / 60
    )
    drag(page, g, (g[0] - 6.2 * per_frame, g[1] + 0.25 * (top[1] - g[1])), steps=10)  # up a quarter, back ~6 frames
    page.wait_for_function("() => window.studio.state().objects.ball.opacity[1] < 2")
    k = doc.doc["objects"][0]["tracks"]["opacity"]["keys"][1]
    assert k["t"] == pytest.approx(2 - 6 / 30) and k["v"] == pytest.approx(0.25, abs=0.01)  # snapped to a frame
    assert len(doc._undo) == 1
    select(page, ("ball", "opacity", 0))
    page.select_option("#inspector select[name=interpolation]", "step")
    settle(page)
    page.wait_for_function("() => window.studio.curve('ball', 'opacity').revision === window.studio.state().revision")
    c = curve(page, "opacity")
    t, v = np.asarray(c["times"]), np.asarray(c["values"])
    assert np.all(v[t < k["t"] - 1e-9] == 1)  # a step segment: the first key's value until the next key


def test_the_inspector_offers_the_fields_a_mode_and_a_shape_kind_registered_in_one_module_declare(studio):
    """The registry's toy orientation mode ('twist', with a per-key 'twist') and a toy shape kind
    ('cross', with 'arm' and 'thickness') appear in the inspector as fields, typed in with the keyboard."""
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "channels"))
    import test_registry as toys

    from inbetweener.channels import registry
    from inbetweener.model.shapes import register_shape, unregister_shape
    from inbetweener.values import Number

    registry.register(
        registry.Interpolator(
            "twist", kind="orientation", build=toys._Twist, key_fields={"twist": registry.Field(Number, 0.0)}
        )
    )
    register_shape(toys.cross_kind())
    try:
        scene = json.loads(json.dumps(toys.TWIST_SCENE))
        scene["objects"][0]["shape"] = {"kind": "cross", "arm": 30, "thickness": 8, "position": [0, 0, 0]}
        scene["objects"][0]["tracks"] = {"orientation": {**scene["objects"][0]["tracks"]["r"]}}
        scene["camera"] = {"position": [0, 0, 500]}
        doc, page = studio(scene)
        select(page, ("a", "orientation", 0))
        page.fill("#inspector input[name=field-twist]", "1.25")
        page.press("#inspector input[name=field-twist]", "Enter")
        settle(page)
        page.wait_for_function("() => window.studio.state().revision === 1")
        assert doc.doc["objects"][0]["tracks"]["orientation"]["keys"][0]["twist"] == 1.25
        assert page.evaluate("() => !!document.querySelector('#inspector input[name=shape-thickness]')")
        page.fill("#inspector input[name=shape-arm]", "44")
        page.press("#inspector input[name=shape-arm]", "Enter")
        settle(page)
        page.wait_for_function("() => window.studio.state().revision === 2")
        assert doc.doc["objects"][0]["shape"]["arm"] == 44
    finally:
        registry.unregister("twist", "orientation")
        unregister_shape("cross")
