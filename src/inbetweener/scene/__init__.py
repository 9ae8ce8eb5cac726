"""Scene files: objects with named tracks, loaded from JSON or YAML and baked to data."""

from .bake import bake, to_csv, to_json
from .load import Scene, SceneObject, build_track, load_scene, read_document
from .schema import schema

__all__ = ["Scene", "SceneObject", "bake", "build_track", "load_scene", "read_document", "schema", "to_csv", "to_json"]
