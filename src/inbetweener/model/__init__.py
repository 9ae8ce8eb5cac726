"""The scene model: frozen, picklable pydantic types for everything a scene file says.

``Scene.model_validate(doc)`` checks a document; ``scene.dump()`` writes it back as given;
:func:`json_schema` is the scene file's JSON Schema, generated from these types.
"""

from .base import Model
from .parse import parse_scene
from .scene import SCENE_VERSION, Camera, Canvas, PathSpec, Scene, SceneObject, SpeedPreset
from .shapes import SHAPES, AnyShape, Shape, register_shape, shape_kinds
from .tracks import (
    AnyTrack,
    Handle,
    Handles,
    ImageMorphTrack,
    Key,
    OrientationKey,
    OrientationTrack,
    ShapeKey,
    ShapeTrack,
    ValueTrack,
)

__all__ = [
    "AnyTrack",
    "Model",
    "parse_scene",
    "SCENE_VERSION",
    "Camera",
    "Canvas",
    "PathSpec",
    "Scene",
    "SceneObject",
    "SpeedPreset",
    "SHAPES",
    "register_shape",
    "shape_kinds",
    "AnyShape",
    "Shape",
    "Handle",
    "Handles",
    "ImageMorphTrack",
    "Key",
    "OrientationKey",
    "OrientationTrack",
    "ShapeKey",
    "ShapeTrack",
    "ValueTrack",
]
