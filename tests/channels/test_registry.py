"""The registry's promise for every kind: a mode (or a shape kind) added in one module is accepted by
the model, listed in the schema, compiled, baked, drawn and offered by the studio's inspector; a
field of another mode is a one-line error naming the modes that read it; what Blender stores on every
key loads inert."""

from __future__ import annotations

import json

import jsonschema
import numpy as np
import pytest

from inbetweener import InputError, load_scene
from inbetweener.channels import registry
from inbetweener.channels.modes.orientation import OrientationSegments
from inbetweener.rotation import quaternion as qt
from inbetweener.scene import schema


class _Twist(OrientationSegments):
    """A toy orientation mode: slerp, with each key's ``twist`` (radians about z) added in the middle
    of the segment leaving it."""

    def __init__(self, track):
        self.q = track.keys
        self.twist = np.array([track.key_field(i, "twist") or 0.0 for i in range(len(track.times))])

    def __call__(self, i, u):
        from inbetweener.rotation.interpolate import slerp

        base = np.array([slerp(self.q[a], self.q[a + 1], b) for a, b in zip(i, u)])
        bump = np.sin(np.pi * u) * self.twist[i] / 2
        turn = np.stack([np.cos(bump), 0 * bump, 0 * bump, np.sin(bump)], axis=-1)
        return qt.mul(turn, base)


@pytest.fixture
def twist():
    from inbetweener.values import Number

    mode = registry.Interpolator(
        "twist", kind="orientation", build=_Twist, key_fields={"twist": registry.Field(Number, 0.0, doc="a toy")}
    )
    registry.register(mode)
    yield mode
    registry.unregister("twist", "orientation")


TWIST_SCENE = {
    "inbetweener": 1,
    "objects": [
        {
            "id": "a",
            "tracks": {
                "r": {
                    "type": "orientation",
                    "interpolation": "twist",
                    "keys": [{"t": 0, "quat": [1, 0, 0, 0], "twist": 0.8}, {"t": 1, "quat": [1, 0, 0, 0]}],
                }
            },
        }
    ],
}


def test_an_orientation_mode_added_in_one_module_is_in_the_schema_and_bakes(twist):
    s = schema()
    assert "twist" in s["$defs"]["OrientationTrack"]["properties"]["interpolation"]["enum"]
    assert s["$defs"]["OrientationKey"]["properties"]["twist"]["x-modes"] == ["twist"]
    jsonschema.Draft202012Validator(s).validate(TWIST_SCENE)
    r = load_scene(TWIST_SCENE).objects[0].tracks["r"]
    q = r(np.array([0.0, 0.5, 1.0]))
    # identity keys: the turn is the twist alone, 0.8 rad about z at the middle (cos(0.4), 0, 0, sin(0.4))
    np.testing.assert_allclose(q[1], [np.cos(0.4), 0, 0, np.sin(0.4)], atol=1e-12)
    np.testing.assert_allclose(q[[0, 2]], [[1, 0, 0, 0], [1, 0, 0, 0]], atol=1e-12)
    w = r(np.array([0.25]), order=1)[0]  # its angular velocity by the default central difference
    np.testing.assert_allclose(w, [0, 0, 0.8 * np.pi * np.cos(np.pi * 0.25)], atol=1e-5)


def test_an_orientation_mode_s_field_on_another_mode_names_the_mode(twist):
    doc = json.loads(json.dumps(TWIST_SCENE))
    doc["objects"][0]["tracks"]["r"]["interpolation"] = "slerp"
    with pytest.raises(
        InputError, match=r"keys\[0\]\.twist: twist applies to 'twist'; this key's segments are 'slerp'"
    ):
        load_scene(doc)


def test_a_registered_mode_is_no_longer_accepted_once_removed():
    with pytest.raises(InputError, match=r"keys\[0\]\.twist: unknown field 'twist'"):  # its field went with it
        load_scene(TWIST_SCENE)
    doc = json.loads(json.dumps(TWIST_SCENE))
    del doc["objects"][0]["tracks"]["r"]["keys"][0]["twist"]
    with pytest.raises(InputError, match="unknown orientation interpolation 'twist'"):
        load_scene(doc)


def cross_kind():
    """A toy shape kind: a plus sign of two bars, ``arm`` long and ``thickness`` wide (a class defined
    in one place, registered by whoever uses it)."""
    from typing import Literal

    from inbetweener.model.shapes import Shape
    from inbetweener.path.outline import Outline
    from inbetweener.values import PositiveNumber

    class Cross(Shape):
        kind: Literal["cross"]
        arm: PositiveNumber = 40
        thickness: PositiveNumber = 10

        def outline(self):
            a, t = float(self.arm), float(self.thickness) / 2
            return Outline.polygon(
                [
                    [-t, -a],
                    [t, -a],
                    [t, -t],
                    [a, -t],
                    [a, t],
                    [t, t],
                    [t, a],
                    [-t, a],
                    [-t, t],
                    [-a, t],
                    [-a, -t],
                    [-t, -t],
                ]
            )

    return Cross


@pytest.fixture
def cross():
    from inbetweener.model.shapes import register_shape, unregister_shape

    yield register_shape(cross_kind())
    unregister_shape("cross")


CROSS_SCENE = {
    "inbetweener": 1,
    "duration": 1,
    "canvas": {"width": 100, "height": 100, "background": "#000000"},
    "objects": [
        {"id": "x", "shape": {"kind": "cross", "arm": 30, "thickness": 8, "fill": "#ffffff", "position": [50, 50]}}
    ],
}


def test_a_shape_kind_added_in_one_module_is_in_the_schema_is_drawn_and_exported(cross, tmp_path):
    from inbetweener.interop.lottie import export_lottie
    from inbetweener.render.raster import draw_frame

    s = schema()
    assert {"$ref": "#/$defs/Cross"} in s["$defs"]["SceneObject"]["properties"]["shape"]["oneOf"]
    jsonschema.Draft202012Validator(s).validate(CROSS_SCENE)
    scene = load_scene(CROSS_SCENE)
    img = draw_frame(scene, 0)
    lit = img[..., 0] > 128
    assert lit[50, 22] and lit[22, 50] and lit[50, 78] and not lit[30, 30]  # the arms, not the corners
    assert lit.sum() == pytest.approx(2 * 60 * 8 - 8 * 8, rel=0.05)
    doc, _ = export_lottie(scene)
    shapes = [
        it for layer in doc["layers"] for item in layer.get("shapes", []) for it in item["it"] if it["ty"] == "sh"
    ]
    assert len(shapes) == 1 and len(shapes[0]["ks"]["k"]["v"]) == 12


def test_an_unknown_shape_kind_lists_the_registered_ones(cross):
    doc = json.loads(json.dumps(CROSS_SCENE))
    doc["objects"][0]["shape"]["kind"] = "crosss"
    with pytest.raises(InputError, match=r"objects\[0\]\.shape\.kind: unknown value 'crosss'; expected one of .*cross"):
        load_scene(doc)
