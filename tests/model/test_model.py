"""The scene model: round trips, the generated schema, pickling, the interpolator registry."""

from __future__ import annotations

import json
import pickle
from pathlib import Path

import jsonschema
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings

import inbetweener
from inbetweener import InputError, load_scene
from inbetweener.cli import demo_scene_path, main
from inbetweener.model import Scene as SceneModel
from inbetweener.model.schema import shipped_schema_text
from inbetweener.scene import bake, dump, dumps, parse_scene, save_scene, schema
from scenes import mutated_scene
from scenes import scene as scenes

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = sorted((ROOT / "examples").glob("*.json")) + [ROOT / "examples" / "ball.yaml", demo_scene_path()]


def _times(scene):
    return np.linspace(-0.5, scene.duration + 0.5, 23)


def test_the_shipped_schema_is_what_the_model_generates():
    from inbetweener.model.schema import schema_text

    assert shipped_schema_text() == schema_text()


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_examples_round_trip(path, tmp_path):
    scene = load_scene(path)
    again = load_scene(dump(scene), base=scene.base)
    assert again.model == scene.model
    assert bake(again, _times(scene)) == bake(scene, _times(scene))
    assert dump(scene) == inbetweener.scene.read_document(path)  # the user's own form, defaults left out
    # a file written by save_scene is canonical: loading and saving it again gives the same bytes
    out = tmp_path / ("s" + path.suffix)
    (tmp_path / "assets").symlink_to(path.parent / "assets")  # asset paths are relative to the scene file
    save_scene(scene, out)
    first = out.read_bytes()
    save_scene(load_scene(out), out)
    assert out.read_bytes() == first


def test_values_keep_the_users_form(tmp_path):
    doc = {
        "inbetweener": 1,
        "fps": 24,
        "objects": [
            {
                "id": "a",
                "shape": {"kind": "rect", "fill": "#ff8800"},
                "tracks": {
                    "opacity": {"keys": [{"t": 0, "v": 1}, {"t": 0.1, "v": 0.30000000000000004}]},
                    "fill": {"keys": [{"t": 0, "v": "#ff8800"}, {"t": 1, "v": [0.1, 0.2, 0.3]}]},
                },
            }
        ],
    }
    out = tmp_path / "a.json"
    save_scene(load_scene(doc), out)
    text = out.read_text()
    assert '"#ff8800"' in text and '"fps": 24,' in text and '"v": 1}' in text and "0.30000000000000004" in text
    assert json.loads(text) == doc
    save_scene(load_scene(doc), tmp_path / "a.yaml")
    assert load_scene(tmp_path / "a.yaml").model == load_scene(doc).model


@pytest.mark.slow
@settings(max_examples=60, deadline=None, suppress_health_check=list(HealthCheck))
@given(scenes())
def test_generated_scenes_round_trip_and_agree_with_the_schema(doc):
    jsonschema.Draft202012Validator(schema()).validate(doc)
    scene = load_scene(doc)
    again = load_scene(json.loads(dumps(scene)))
    assert again.model == scene.model
    t = _times(scene)
    assert bake(again, t) == bake(scene, t)
    assert pickle.loads(pickle.dumps(scene.model)) == scene.model
    assert bake(pickle.loads(pickle.dumps(scene)), t) == bake(scene, t)


_VALIDATOR = jsonschema.Draft202012Validator(schema())


@pytest.mark.slow
@settings(max_examples=200, deadline=None, suppress_health_check=list(HealthCheck))
@given(mutated_scene())
def test_the_model_and_the_schema_accept_and_refuse_the_same_documents(doc):
    schema_ok = _VALIDATOR.is_valid(doc)
    try:
        parse_scene(doc)
        model_ok = True
    except InputError as e:
        model_ok, why = False, str(e)
    assert model_ok == schema_ok, (
        doc,
        None if model_ok else why,
        None if schema_ok else next(_VALIDATOR.iter_errors(doc)).message,
    )


def test_a_mode_registered_in_a_test_is_usable_in_scene_files_and_the_schema():
    """A toy mode: each segment is a straight line scaled by the key's 'wobble' (default 1)."""
    from inbetweener.channels import registry
    from inbetweener.values import Number

    def toy(track):
        t, p = track.times, track.values
        c = np.zeros((4, len(t) - 1, p.shape[1]))
        c[0] = p[:-1]
        c[1] = (p[1:] - p[:-1]) * track.per_key("wobble")[:-1, None]
        return c

    registry.register(registry.Interpolator("toy", toy, key_fields={"wobble": (Number, 1.0)}))
    try:
        doc = {
            "inbetweener": 1,
            "objects": [
                {
                    "id": "a",
                    "tracks": {
                        "x": {
                            "interpolation": "toy",
                            "keys": [{"t": 0, "v": 0, "wobble": 0.5}, {"t": 1, "v": 10}, {"t": 2, "v": 0}],
                        }
                    },
                }
            ],
        }
        s = schema()
        assert "toy" in s["$defs"]["ValueTrack"]["properties"]["interpolation"]["enum"]
        assert s["$defs"]["Key"]["properties"]["wobble"] == {
            "type": "number",
            "minimum": -1e12,
            "maximum": 1e12,
            "default": 1.0,
            "x-modes": ["toy"],  # which modes read it, and that it is a mode field (the studio's inspector)
            "x-stored": False,
        }
        jsonschema.Draft202012Validator(s).validate(doc)
        x = load_scene(doc).objects[0].tracks["x"]
        np.testing.assert_allclose(x([0.5, 1.5]), [2.5, 5.0])
        assert dump(load_scene(doc)) == doc
        bad = json.loads(json.dumps(doc))
        bad["objects"][0]["tracks"]["x"]["keys"][0]["wobble"] = "x"
        with pytest.raises(InputError, match=r"keys\[0\]\.wobble: expected a number"):
            load_scene(bad)
    finally:
        registry.unregister("toy")
    with pytest.raises(InputError, match="unknown field 'wobble'"):  # its field went with it
        load_scene(doc)


def _scene_file(tmp_path, obj, **top):
    p = tmp_path / "s.json"
    p.write_text(json.dumps({"inbetweener": 1, "objects": [obj], **top}))
    return p


@pytest.mark.parametrize("command", [["bake"], ["render", "--frame", "0"]])
@pytest.mark.parametrize(
    "obj, message",
    [
        (
            {"id": "ball", "shape": {"kind": "ellipse"}, "tracks": {"positon": {"keys": [{"t": 0, "v": [0, 0]}]}}},
            "objects[0].tracks.positon: a ellipse has no property 'positon' to animate; expected one of",
        ),
        (
            {"id": "star", "shape": {"kind": "regular", "sides": "abc"}},
            "objects[0].shape.sides: expected a whole number, got a string",
        ),
        ({"id": "p", "shape": {"kind": "path", "svg": "M 0 0 L 10"}}, "objects[0].shape.svg: malformed SVG path data"),
        (
            {"id": "card", "shape": {"kind": "rect"}, "tracks": {"position": {"keys": [{"t": 0, "v": [0, 0, -100]}]}}},
            "objects[0]: object 'card' is a card in 3-D (a 3-D position or an orientation); the scene needs a 'camera'",
        ),
    ],
)
def test_mistakes_are_refused_at_load_from_the_command_line(tmp_path, capsys, command, obj, message):
    path = _scene_file(tmp_path, obj)
    out = tmp_path / ("o.json" if command[0] == "bake" else "o.png")
    code = main([command[0], str(path), "-o", str(out), *command[1:]])
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1, err
    assert f"inbetweener: error: {path}: {message}" in err
    assert not out.exists()


def test_models_are_frozen():
    model = parse_scene({"inbetweener": 1, "objects": [{"id": "a"}]})
    with pytest.raises(Exception):
        model.fps = 3
    assert isinstance(model, SceneModel)


@pytest.mark.parametrize(
    "value, where, message",
    [
        ([1, float("nan"), 3], "[1]", "expected a finite number"),
        ([1, 2, float("inf")], "[2]", "expected a finite number"),
        ([0, True, 2], "[1]", "expected a number, got a boolean"),
        ([1, 2e12], "[1]", "2e+12 is beyond the largest number"),
        ([[1, 2], [3, "4"]], "[1][1]", "expected a number, got a string"),
        ([[1, 2], [3, 4, 5]], "[1]", "the lists are not all the same shape"),
    ],
)
def test_a_bad_number_in_a_list_value_is_named_by_its_place(value, where, message):
    """Lists of plain numbers are checked in one pass; whatever fails it is found and named."""
    doc = {
        "inbetweener": 1,
        "objects": [{"id": "a", "tracks": {"x": {"keys": [{"t": 0, "v": [0, 0, 0]}, {"t": 1, "v": value}]}}}],
    }
    with pytest.raises(InputError) as e:
        load_scene(doc)
    assert str(e.value).startswith(f"objects[0].tracks.x.keys[1].v{where}: {message}"), str(e.value)
