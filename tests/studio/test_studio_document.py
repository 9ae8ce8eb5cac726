"""The studio's document: operations applied through the scene model (refused with the command
line's located messages, the document unchanged), drags as one undo step, undo/redo, stale
revisions, atomic saves with a .bak, and the file changed on disk."""

from __future__ import annotations

import json
import os
import re

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from inbetweener.errors import InputError
from inbetweener.scene import bake, load_scene
from inbetweener.studio.document import Document, StaleRevision

SCENE = {
    "inbetweener": 1,
    "canvas": {"width": 200, "height": 100, "fps": 30, "duration": 2},
    "objects": [
        {
            "id": "ball",
            "shape": {"kind": "ellipse", "width": 10},
            "tracks": {
                "position": {
                    "keys": [{"t": 0, "v": [0, 0]}, {"t": 1, "v": [100, 50]}, {"t": 2, "v": [150, 20]}],
                    "interpolation": "bezier",
                },
                "opacity": {"keys": [{"t": 0, "v": 1}, {"t": 2, "v": 0}]},
            },
        },
        {
            "id": "box",
            "shape": {"kind": "rect", "width": 10, "height": 10},
            "path": {"points": [[0, 0], [50, 50], [100, 0]], "curve": "catmull-rom"},
        },
    ],
}


@pytest.fixture
def doc(tmp_path):
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(SCENE))
    return Document(path)


def key(track="position", index=1, object="ball"):  # noqa: A002
    return {"object": object, "track": track, "index": index}


def test_an_edit_changes_what_bakes_and_undo_redo_walk_the_history(doc):
    r = doc.apply({"op": "set_value", "key": key(), "value": [80, 60]}, doc.revision)
    assert r == 1 and bake(doc.scene(), [1.0])["objects"]["ball"]["position"] == [[80.0, 60.0]]
    doc.apply({"op": "set_ease", "key": key("opacity", 0), "ease": "ease-in-out"}, doc.revision)
    doc.undo()
    doc.undo()
    assert bake(doc.scene(), [1.0])["objects"]["ball"]["position"] == [[100.0, 50.0]]
    with pytest.raises(InputError, match="nothing to undo"):
        doc.undo()
    doc.redo()
    assert doc.doc["objects"][0]["tracks"]["position"]["keys"][1]["v"] == [80, 60]


@pytest.mark.parametrize(
    "op, message",
    [
        (
            {"op": "set_ease", "key": key("opacity", 0), "ease": "cubic-bezier(1.5,0,0,1)"},
            "cubic-bezier x1 = 1.5 is outside [0, 1]",
        ),
        ({"op": "move_keys", "keys": [key(index=0)], "dt": 1.0}, "must increase strictly"),
        (
            {"op": "set_handle", "key": key(), "side": "left", "dt": 0.3, "dv": [1, 1], "type": "free"},
            "a left handle's dt must be <= 0",
        ),
        ({"op": "set_interpolation", "key": key(index=0), "interpolation": "wobbly"}, "unknown interpolation 'wobbly'"),
        ({"op": "set_value", "key": key(index=7), "value": 1}, "key 7 does not exist (3 keys)"),
        ({"op": "teleport"}, "unknown operation 'teleport'"),
        ({"op": "delete_keys", "keys": [key("opacity", 0), key("opacity", 1)]}, "a track keeps at least one key"),
        ({"op": "insert_key", "t": 1, "tracks": 3}, "'insert_key' has a field of the wrong type"),  # were TypeErrors
        ({"op": "insert_key", "t": 1, "tracks": [["ball"]]}, "'insert_key' has a field of the wrong type"),
        (["not", "an", "operation"], "unknown operation None"),
    ],
)
def test_a_bad_edit_is_refused_with_a_located_message_and_changes_nothing(doc, op, message):
    before, revision = doc.text(), doc.revision
    with pytest.raises(InputError, match=re.escape(message)) as e:
        doc.apply(op, doc.revision)
    assert "\n" not in str(e.value)
    assert doc.text() == before and doc.revision == revision


def test_a_drag_is_one_undo_step_and_escape_leaves_no_trace(doc):
    before = doc.text()
    doc.begin(doc.revision)
    for k in range(1, 51):  # 50 moves, each the total change from where the drag began
        doc.update({"op": "move_keys", "keys": [key(index=1), key(index=2)], "dt": 0.004 * k})
    doc.commit()
    times = [k["t"] for k in doc.doc["objects"][0]["tracks"]["position"]["keys"]]
    assert times == [0, pytest.approx(1.2), pytest.approx(2.2)]  # no drift: 0.2 from the start, not a sum of steps
    doc.undo()
    assert doc.text() == before
    doc.redo()
    assert [k["t"] for k in doc.doc["objects"][0]["tracks"]["position"]["keys"]] == times
    after, history = doc.text(), len(doc._undo)
    doc.begin(doc.revision)
    doc.update({"op": "set_value", "key": key(), "value": [0, 0]})
    doc.cancel()
    assert doc.text() == after and len(doc._undo) == history


def test_an_edit_on_a_stale_revision_is_refused(doc):
    doc.apply({"op": "set_value", "key": key(), "value": [1, 2]}, 0)
    with pytest.raises(StaleRevision, match="based on revision 0, the document is at 1"):
        doc.apply({"op": "set_value", "key": key(), "value": [3, 4]}, 0)
    with pytest.raises(StaleRevision):
        doc.save(0)


def test_saves_are_atomic_keep_a_bak_and_repeat_byte_for_byte(doc, tmp_path, monkeypatch):
    path = doc.path
    original = path.read_bytes()
    doc.save(doc.revision)  # no edits: the canonical text of the same scene
    first = path.read_bytes()
    doc.save(doc.revision)
    assert path.read_bytes() == first
    doc.apply({"op": "set_value", "key": key(), "value": [7, 7]}, doc.revision)
    doc.save(doc.revision)
    assert (tmp_path / "scene.json.bak").read_bytes() in (first, original) and not doc.dirty
    assert load_scene(path).objects[0].tracks["position"]([1.0]).tolist() == [[7.0, 7.0]]
    saved = path.read_bytes()
    doc.apply({"op": "set_value", "key": key(), "value": [9, 9]}, doc.revision)

    def interrupted(src, dst):  # the machine stops just before the rename
        raise OSError(5, "Input/output error")

    monkeypatch.setattr(os, "replace", interrupted)
    with pytest.raises(InputError, match="cannot write"):
        doc.save(doc.revision)
    monkeypatch.undo()
    assert path.read_bytes() == saved and doc.dirty
    assert not [p for p in tmp_path.iterdir() if ".inb" in p.name]


def test_the_file_changed_on_disk_reloads_or_conflicts(doc):
    other = json.loads(json.dumps(SCENE))
    other["objects"][0]["tracks"]["opacity"]["keys"][1]["v"] = 0.5
    doc.path.write_text(json.dumps(other))
    assert doc.check_disk() == "reloaded"  # no unsaved edits: the file's version is the document now
    assert doc.doc["objects"][0]["tracks"]["opacity"]["keys"][1]["v"] == 0.5 and not doc.dirty
    doc.apply({"op": "set_value", "key": key("opacity", 0), "value": 0.9}, doc.revision)
    other["objects"][0]["tracks"]["opacity"]["keys"][1]["v"] = 0.25
    doc.path.write_text(json.dumps(other))
    assert doc.check_disk() == "conflict"
    assert doc.doc["objects"][0]["tracks"]["opacity"]["keys"][0]["v"] == 0.9  # the edit is kept
    with pytest.raises(StaleRevision, match="changed on disk"):
        doc.save(doc.revision)
    doc.overwrite()
    doc.save(doc.revision)
    assert json.loads(doc.path.read_text())["objects"][0]["tracks"]["opacity"]["keys"][0]["v"] == 0.9


def test_objects_tracks_and_path_points(doc):
    doc.apply({"op": "add_object", "spec": {"id": "dot", "shape": {"kind": "ellipse", "width": 4}}}, doc.revision)
    doc.apply(
        {
            "op": "add_track",
            "object": "dot",
            "track": "opacity",
            "spec": {"keys": [{"t": 0, "v": 0}, {"t": 1, "v": 1}]},
        },
        doc.revision,
    )
    doc.apply({"op": "add_key", "object": "dot", "track": "opacity", "t": 0.5, "v": 0.2}, doc.revision)
    assert doc.state()["objects"]["dot"] == {"opacity": [0, 0.5, 1]}
    doc.apply({"op": "move_path_point", "object": "box", "index": 1, "point": [50, 80]}, doc.revision)
    assert bake(doc.scene(), [1.0])["objects"]["box"]["position"][0][1] > 50
    doc.apply({"op": "delete_object", "object": "dot"}, doc.revision)
    assert "dot" not in doc.state()["objects"]
    with pytest.raises(InputError, match="a rect has no property 'wobble'"):
        doc.apply(
            {"op": "add_track", "object": "box", "track": "wobble", "spec": {"keys": [{"t": 0, "v": 1}]}}, doc.revision
        )


def test_a_new_scene_is_made_when_first_saved(tmp_path):
    doc = Document(tmp_path / "new.json")
    assert not (tmp_path / "new.json").exists() and doc.dirty
    doc.save(doc.revision)
    assert [o.id for o in load_scene(tmp_path / "new.json").objects] == ["object"]


OPS = st.one_of(
    st.builds(
        lambda i, v: {"op": "set_value", "key": key("opacity", i), "value": v}, st.integers(0, 2), st.floats(-2, 2)
    ),
    st.builds(lambda i, dt: {"op": "move_keys", "keys": [key(index=i)], "dt": dt}, st.integers(0, 2), st.floats(-1, 1)),
    st.builds(
        lambda i, e: {"op": "set_ease", "key": key("opacity", i), "ease": e},
        st.integers(0, 1),
        st.sampled_from(["ease-in", "sine-out", "steps(3, end)", "cubic-bezier(.2,.8,.3,1)", "nonsense", None]),
    ),
    st.builds(
        lambda i, ty: {"op": "set_handle_type", "key": key(index=i), "side": "right", "type": ty},
        st.integers(0, 2),
        st.sampled_from(["vector", "auto", "auto-clamped", "free"]),
    ),
    st.builds(lambda t: {"op": "add_key", "object": "ball", "track": "opacity", "t": t, "v": 0.5}, st.floats(0, 2)),
)


@pytest.mark.slow
@settings(max_examples=60, deadline=None, suppress_health_check=list(HealthCheck))
@given(st.lists(OPS, max_size=12))
def test_any_edits_then_undo_all_give_back_the_original(tmp_path_factory, ops):
    path = tmp_path_factory.mktemp("doc") / "scene.json"
    path.write_text(json.dumps(SCENE))
    doc = Document(path)
    original, applied = doc.text(), 0
    for op in ops:
        try:
            doc.apply(op, doc.revision)
            applied += 1
        except InputError:
            pass  # refused: nothing changed (checked by the loader of every applied state below)
        load_scene(doc.doc, base=str(tmp_path_factory.getbasetemp()))
    for _ in range(applied):
        doc.undo()
    assert doc.text() == original
    assert np.isfinite(bake(doc.scene(), np.linspace(0, 2, 9))["objects"]["ball"]["opacity"]).all()


def test_a_paths_speed_curve_is_a_track_and_batches_pastes_and_shape_fields(doc):
    doc.apply(
        {"op": "add_track", "object": "ball", "track": "scale", "spec": {"keys": [{"t": 0, "v": 1}]}}, doc.revision
    )
    speed = {"keys": [{"t": 0, "v": 0}, {"t": 1, "v": 0.2}, {"t": 2, "v": 1}], "interpolation": "linear"}
    doc.doc["objects"][1]["path"]["speed"] = speed  # as a scene file may have it
    doc = Document(doc.path, doc.doc)
    assert doc.state()["objects"]["box"] == {"path.speed": [0, 1, 2]}
    before = bake(doc.scene(), [1.0])["objects"]["box"]["position"][0]
    doc.apply({"op": "set_value", "key": key("path.speed", 1, "box"), "value": 0.8}, doc.revision)
    assert bake(doc.scene(), [1.0])["objects"]["box"]["position"][0] != before
    doc.apply({"op": "delete_track", "object": "box", "track": "path.speed"}, doc.revision)
    assert "speed" not in doc.doc["objects"][1]["path"] and doc.state()["objects"]["box"] == {}
    # a batch is one undo step; a refused part refuses all of it
    doc.apply(
        {
            "op": "batch",
            "ops": [
                {"op": "set_value", "key": key("opacity", 0), "value": 0.5},
                {"op": "move_keys", "keys": [key("opacity", 1)], "dt": -0.5},
            ],
        },
        doc.revision,
    )
    assert doc.state()["objects"]["ball"]["opacity"] == [0, 1.5]
    with pytest.raises(InputError, match="must increase strictly"):
        doc.apply(
            {
                "op": "batch",
                "ops": [
                    {"op": "set_value", "key": key("opacity", 0), "value": 0.1},
                    {"op": "move_keys", "keys": [key("opacity", 1)], "dt": -1.5},
                ],
            },
            doc.revision,
        )
    doc.undo()
    assert doc.state()["objects"]["ball"]["opacity"] == [0, 2]
    # pasted keys keep their spacing from the playhead and replace keys at their times
    copied = [
        {"object": "ball", "track": "position", "key": {"t": 1, "v": [9, 9]}},
        {"object": "ball", "track": "position", "key": {"t": 2, "v": [8, 8]}},
    ]
    doc.apply({"op": "paste_keys", "keys": copied, "at": 0}, doc.revision)
    assert [(k["t"], k["v"]) for k in doc.doc["objects"][0]["tracks"]["position"]["keys"]] == [
        (0, [9, 9]),
        (1, [8, 8]),
        (2, [150, 20]),
    ]
    doc.apply({"op": "set_shape", "object": "ball", "field": "width", "value": 30}, doc.revision)
    assert doc.doc["objects"][0]["shape"]["width"] == 30
    with pytest.raises(InputError, match="kind is chosen when the object is made"):
        doc.apply({"op": "set_shape", "object": "ball", "field": "kind", "value": "rect"}, doc.revision)
    with pytest.raises(InputError, match="expected a number"):
        doc.apply({"op": "set_shape", "object": "ball", "field": "width", "value": "wide"}, doc.revision)


def test_moving_one_of_two_aligned_handles_turns_the_other_opposite(doc):
    k = key()
    for side, dt, dv in (("left", -0.3, [-10, 0]), ("right", 0.2, [5, 5])):
        doc.apply({"op": "set_handle", "key": k, "side": side, "type": "aligned", "dt": dt, "dv": dv}, doc.revision)
    h = doc.doc["objects"][0]["tracks"]["position"]["keys"][1]["handles"]
    # the left one keeps its reach in time (0.3) and points away from the right one
    assert h["left"] == {"type": "aligned", "dt": pytest.approx(-0.3), "dv": [pytest.approx(-7.5), pytest.approx(-7.5)]}
    lx, ly, rx, ry = (np.asarray(a)[1] for a in doc.scene().objects[0].tracks["position"].handles)
    for c in range(2):  # the evaluator's handles, per component: key, left and right on one line
        assert (lx[c] - 1) * (ry[c] - [100, 50][c]) == pytest.approx((rx[c] - 1) * (ly[c] - [100, 50][c]))


def test_insert_key_puts_a_key_on_the_curve_where_it_is(tmp_path):
    scene = {
        "inbetweener": 1,
        "canvas": {"width": 200, "height": 100, "fps": 30, "duration": 2},
        "camera": {"position": [0, 0, 400], "look_at": [0, 0, 0], "fov": 40},
        "objects": [
            {
                "id": "card",
                "shape": {"kind": "rect", "width": 20, "height": 10},
                "tracks": {
                    "fill": {"keys": [{"t": 0, "v": "#ff0000"}, {"t": 2, "v": "#0000ff"}], "space": "oklab"},
                    "opacity": {"keys": [{"t": 0, "v": 1}, {"t": 2, "v": 0}], "ease": "ease-in"},
                    "orientation": {"keys": [{"t": 0, "euler": [0, 0, 0]}, {"t": 2, "euler": [30, 90, 0]}]},
                },
                "path": {
                    "points": [[0, 0, 0], [50, 50, 0], [100, 0, 0]],
                    "speed": {
                        "keys": [{"t": 0, "v": 0, "tangent": 0.2}, {"t": 2, "v": 1, "tangent": 0.9}],
                        "interpolation": "hermite",
                    },
                },
            },
            {
                "id": "ball",
                "shape": {"kind": "ellipse", "width": 10},
                "tracks": {
                    "rotation": {"keys": [{"t": 0, "v": 0}, {"t": 2, "v": 270}], "angle": "deg"},
                    "scale": {
                        "keys": [{"t": 0, "v": [1, 1]}, {"t": 1, "v": [2, 3]}, {"t": 2, "v": [1, 1]}],
                        "interpolation": "bezier",
                    },
                },
            },
        ],
    }
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(scene))
    doc = Document(path)
    tracks = [
        ("card", "fill"),
        ("card", "opacity"),
        ("card", "orientation"),
        ("card", "path.speed"),
        ("ball", "rotation"),
        ("ball", "scale"),
    ]
    t = 0.7
    before = bake(doc.scene(), [t, 0.3, 1.6])["objects"]
    doc.apply({"op": "insert_key", "tracks": [{"object": o, "track": n} for o, n in tracks], "t": t}, doc.revision)
    after = bake(doc.scene(), [t, 0.3, 1.6])["objects"]
    for o, n in tracks:
        assert 0.7 in doc.state()["objects"][o][n]
    for o in ("card", "ball"):
        for prop, values in before[o].items():  # at the key itself: the value it had (the curve passes where it did)
            np.testing.assert_allclose(
                np.asarray(after[o][prop][0]), np.asarray(values[0]), atol=1e-9, err_msg=f"{o}.{prop}"
            )
    doc.undo()
    assert 0.7 not in doc.state()["objects"]["card"]["opacity"]
    with pytest.raises(InputError, match="is not a track of values or orientations"):
        doc.apply({"op": "insert_key", "tracks": [{"object": "card", "track": "nothing"}], "t": 1}, doc.revision)
    with pytest.raises(InputError, match="a key's time is a number"):
        doc.apply({"op": "insert_key", "tracks": [{"object": "card", "track": "opacity"}], "t": "soon"}, doc.revision)


JSON = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(-3, 3)
    | st.floats(-3, 3)
    | st.sampled_from(["ball", "position", "left", "aligned", "x"]),
    lambda inner: (
        st.lists(inner, max_size=3)
        | st.dictionaries(
            st.sampled_from(
                ["object", "track", "index", "t", "v", "key", "keys", "dt", "dv", "type", "side", "fields", "ops", "op"]
            ),
            inner,
            max_size=4,
        )
    ),
    max_leaves=8,
)


@pytest.mark.slow
@settings(max_examples=300, deadline=None, suppress_health_check=list(HealthCheck))
@given(
    st.sampled_from([*__import__("inbetweener.studio.document", fromlist=["OPERATIONS"]).OPERATIONS, "insert_key"]),
    st.dictionaries(
        st.sampled_from(
            [
                "key",
                "keys",
                "object",
                "track",
                "index",
                "t",
                "v",
                "value",
                "dt",
                "dv",
                "side",
                "type",
                "fields",
                "ops",
                "at",
                "tracks",
                "point",
                "field",
                "spec",
                "interpolation",
                "ease",
            ]
        ),
        JSON,
        max_size=5,
    ),
)
def test_any_operation_with_any_fields_is_applied_or_refused_with_a_located_message(tmp_path_factory, name, fields):
    path = tmp_path_factory.mktemp("fuzz") / "scene.json"
    path.write_text(json.dumps(SCENE))
    doc = Document(path)
    before = doc.text()
    try:
        doc.apply({**fields, "op": name}, doc.revision)
    except InputError as e:
        assert "\n" not in str(e) and len(str(e)) < 400
        assert doc.text() == before
