"""Scene files: loading JSON and YAML, the shipped JSON Schema, baking."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import numpy as np
import pytest

from inbetweener import InputError, load_scene
from inbetweener.cli import demo_scene_path
from inbetweener.scene import bake, schema, to_csv

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = sorted((ROOT / "examples").glob("*.json")) + [demo_scene_path()]


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_examples_load_bake_and_validate(path):
    scene = load_scene(path)
    baked = bake(scene, scene.frame_times())
    assert len(baked["times"]) == max(1, round(scene.duration * scene.fps))  # frames at i/fps: the duration exactly
    doc = json.loads(path.read_text())
    jsonschema.Draft202012Validator(schema()).validate(doc)
    for obj in scene.objects:
        for name, values in baked["objects"][obj.id].items():
            assert len(values) == len(baked["times"]), name


def test_yaml_and_json_give_the_same_bake():
    a, b = load_scene(ROOT / "examples" / "ball.json"), load_scene(ROOT / "examples" / "ball.yaml")
    t = np.linspace(-1, 3, 50)
    assert bake(a, t) == bake(b, t)


def test_issue_example_values():
    scene = load_scene(ROOT / "examples" / "ball.json")
    tr = scene.objects[0].tracks
    assert tr["x"](np.array([0.0, 1.0, 2.0])).tolist() == pytest.approx([0, 10, 3])
    # y: free right handle (0.3, 2) out of the first key, eased second key (no segment leaves it)
    assert tr["y"](0.0) == pytest.approx(0.0) and tr["y"](1.0) == pytest.approx(5.0)
    assert tr["y"].derivative(0.0) == pytest.approx(2 / 0.3)
    np.testing.assert_allclose(tr["tint"](np.array([0.0, 2.0])), [[1, 0, 0, 1], [0, 0, 1, 1]], atol=1e-9)


def test_chapter_scene_frames():
    scene = load_scene(ROOT / "examples" / "chapter.json")
    np.testing.assert_allclose(scene.frame_times(), [0, 0.25, 0.5, 0.75])  # fps 4, 1 s: 4 frames
    t = scene.frame_times(include_end=True)
    np.testing.assert_allclose(t, [0, 0.25, 0.5, 0.75, 1])
    rot = scene.objects[1].tracks["rotation"](t)
    np.testing.assert_allclose(rot, 315 * t)


def test_csv_columns():
    scene = load_scene(ROOT / "examples" / "chapter.json")
    text = to_csv(bake(scene, [0.0, 0.5]), scene)
    header = text.splitlines()[0].split(",")
    assert header[:5] == ["time", "frog.color.r", "frog.color.g", "frog.color.b", "frog.color.a"]
    assert "curve.control_points.7" in header and "peach.position.y" in header


BAD_DOCS = [
    (
        {
            "inbetweener": 1,
            "objects": [{"id": "a", "tracks": {"x": {"keys": [{"t": 0, "v": 0}], "interpolaton": "linear"}}}],
        },
        "objects[0].tracks.x.interpolaton: unknown field",
    ),
    ({"inbetweener": 2, "objects": []}, "inbetweener: unsupported scene version"),
    (
        {"inbetweener": 1, "objects": [{"id": "a", "tracks": {"x": {"keys": [{"t": 0, "v": 0, "ease": 5}]}}}]},
        "objects[0].tracks.x.keys[0].ease: expected a string",
    ),
    (
        {"inbetweener": 1, "objects": [{"id": "a", "tracks": {"x": {"keys": [{"t": 0}]}}}]},
        "objects[0].tracks.x.keys[0].v: missing field 'v'",
    ),
    (
        {
            "inbetweener": 1,
            "objects": [{"id": "a", "tracks": {"x": {"keys": [{"t": 0, "v": 1}], "interpolation": "smooth"}}}],
        },
        "objects[0].tracks.x.interpolation: unknown interpolation 'smooth'",
    ),
    ({"inbetweener": 1, "objects": [{"id": "a"}, {"id": "a"}]}, "objects[1].id: duplicate object id"),
    ({"inbetweener": 1, "fps": -3, "objects": []}, "fps: expected a positive number"),
]


@pytest.mark.parametrize("doc, message", BAD_DOCS)
def test_loader_and_schema_both_reject(doc, message):
    with pytest.raises(InputError) as err:
        load_scene(doc)
    assert message in str(err.value)
    if "duplicate" not in message:  # uniqueness of ids is beyond JSON Schema
        with pytest.raises(jsonschema.ValidationError):
            jsonschema.Draft202012Validator(schema()).validate(doc)


def test_orientation_tracks_from_every_key_form():
    from inbetweener import rotation as rot

    doc = {
        "inbetweener": 1,
        "objects": [
            {
                "id": "o",
                "tracks": {
                    "r": {
                        "type": "orientation",
                        "keys": [
                            {"t": 0, "euler": [90, 0, 0]},
                            {"t": 1, "quat": [0.5, 0.5, 0.5, 0.5]},
                            {"t": 2, "matrix": [[1, 0, 0], [0, 0, -1], [0, 1, 0]]},
                            {"t": 3, "axis": [0, 0, 1], "angle": 30},
                            {"t": 4, "euler": [10, 20, 30], "order": "zyx", "degrees": True},
                        ],
                    }
                },
            }
        ],
    }
    jsonschema.Draft202012Validator(schema()).validate(doc)
    tr = load_scene(doc).objects[0].tracks["r"]
    expected = [
        rot.from_euler([90, 0, 0], "YXZ", degrees=True),
        [0.5, 0.5, 0.5, 0.5],
        rot.from_axis_angle([1, 0, 0], 90, degrees=True),
        rot.from_axis_angle([0, 0, 1], 30, degrees=True),
        rot.from_euler([10, 20, 30], "zyx", degrees=True),
    ]
    assert rot.angle_between(tr(np.arange(5.0)), np.array(expected)).max() < 1e-12


def test_keyed_turns_do_not_vanish():
    from inbetweener import rotation as rot

    def spin(keys):
        doc = {"inbetweener": 1, "objects": [{"id": "o", "tracks": {"r": {"keys": keys}}}]}
        return load_scene(doc).objects[0].tracks["r"]

    twice = spin([{"t": 0, "axis": [0, 0, 1], "angle": 0}, {"t": 1, "axis": [0, 0, 1], "angle": 720}])
    np.testing.assert_allclose(twice.angular_velocity([0.5])[0], [0, 0, 4 * np.pi])
    heading = spin([{"t": 0, "euler": [0, 10, 0]}, {"t": 1, "euler": [540, 10, 0]}])  # 1.5 turns of heading
    assert np.linalg.norm(heading.angular_velocity([0.3])[0]) == pytest.approx(3 * np.pi)
    assert rot.angle_between(heading(0.5), rot.from_euler([270, 10, 0], "YXZ", degrees=True)) < 1e-12
    short = spin([{"t": 0, "euler": [0, 0, 0]}, {"t": 1, "euler": [30, 40, 0]}])  # two angles change: shortest way
    assert np.linalg.norm(short.angular_velocity([0.5])[0]) < np.radians(60)


def test_euler_keys_converted_together_equal_keys_converted_one_by_one():
    """A track whose keys are all Euler angles of its order converts them in one call; one key with
    an order of its own makes the keys convert one by one: the same track, keyed turns and all."""
    from inbetweener import rotation as rot

    def track(keys, order=None):
        spec = {"keys": keys, **({"order": order} if order else {})}
        return load_scene({"inbetweener": 1, "objects": [{"id": "o", "tracks": {"r": spec}}]}).objects[0].tracks["r"]

    keys = [{"t": i, "euler": [37 * i, 10 + 5 * i, -20 * i]} for i in range(6)] + [{"t": 6, "euler": [545, 35, -100]}]
    together, one_by_one = track(keys), track([{**keys[0], "order": "YXZ"}] + keys[1:])
    t = np.linspace(0, 6, 61)
    assert rot.angle_between(together(t), one_by_one(t)).max() < 1e-12
    np.testing.assert_allclose(together.angular_velocity(t), one_by_one.angular_velocity(t), atol=1e-9)
    with pytest.raises(InputError, match=r"keys\[0\]\.euler: .*meaningless Euler order 'XXZ'"):
        track(keys, order="XXZ")


@pytest.mark.parametrize(
    "keys, message",
    [
        ([{"t": 0, "euler": [0, 0, 0], "order": "XXZ"}], "meaningless Euler order 'XXZ'"),
        ([{"t": 0, "quat": [0, 0, 0, 0]}], "keys[0].quat: a zero quaternion"),
        ([{"t": 0, "matrix": [[1, 0, 0], [0, 1, 0], [0, 0, -1]]}], "keys[0].matrix: not a rotation matrix"),
        ([{"t": 0, "axis": [0, 0, 1]}], "keys[0].axis: an axis key needs 'angle'"),
        ([{"t": 0, "euler": [0, 0, 0], "quat": [1, 0, 0, 0]}], "exactly one of"),
        ([{"t": 0, "euler": [0, 0, 0]}, {"t": 0, "euler": [1, 0, 0]}], "keys[1].t: key times must increase"),
        ([{"t": 0, "euler": [0, 0]}], "keys[0].euler: expected a list of 3 numbers, got 2"),
    ],
)
def test_bad_orientation_keys(keys, message):
    doc = {"inbetweener": 1, "objects": [{"id": "o", "tracks": {"r": {"type": "orientation", "keys": keys}}}]}
    with pytest.raises(InputError) as err:
        load_scene(doc)
    assert message in str(err.value), str(err.value)
    assert "objects[0].tracks.r" in str(err.value)


def test_orientation_bakes_as_quaternions():
    scene = load_scene(ROOT / "examples" / "orientation.json")
    baked = bake(scene, [0.0, 1.0])
    q = np.asarray(baked["objects"]["leaf"]["spin"])
    assert q.shape == (2, 4)
    np.testing.assert_allclose(q[1], [0, 0, 0, 1], atol=1e-12)  # 180° about z after one second of 720°/4 s
    header = to_csv(baked, scene).splitlines()[0].split(",")
    assert header[1:5] == ["leaf.orientation.w", "leaf.orientation.x", "leaf.orientation.y", "leaf.orientation.z"]


def test_blender_handles_on_every_key_are_accepted_and_inert_off_bezier():
    """Blender writes both handles on every key, whatever its interpolation: a right handle on a key
    whose segment is linear changes nothing; on a key after a Bézier segment its left handle acts."""
    keys = [
        {
            "t": 0,
            "v": 0,
            "interpolation": "linear",
            "handles": {"left": {"type": "free", "dt": -0.3, "dv": 1}, "right": {"type": "free", "dt": 0.3, "dv": 4}},
        },
        {"t": 1, "v": 2},
        {"t": 2, "v": 1},
    ]
    plain = [{"t": 0, "v": 0, "interpolation": "linear"}, {"t": 1, "v": 2}, {"t": 2, "v": 1}]

    def scene(k):
        return {"inbetweener": 1, "objects": [{"id": "a", "tracks": {"x": {"keys": k}}}]}

    t = np.linspace(-0.5, 2.5, 31)
    np.testing.assert_array_equal(
        bake(load_scene(scene(keys)), t)["objects"]["a"]["x"], bake(load_scene(scene(plain)), t)["objects"]["a"]["x"]
    )
    # on a Bézier segment the same handle bends the curve
    keys[0]["interpolation"] = plain[0]["interpolation"] = "bezier"
    assert (
        bake(load_scene(scene(keys)), t)["objects"]["a"]["x"] != bake(load_scene(scene(plain)), t)["objects"]["a"]["x"]
    )
