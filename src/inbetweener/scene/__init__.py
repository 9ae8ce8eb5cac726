"""Scene files: read into the scene model, compiled into channels, baked to data, written back."""

from ..model.schema import json_schema as schema
from .bake import bake, bake_batch, to_csv, to_json
from .compile import CompiledObject, CompiledScene, build_track, compile_scene
from .io import dump, dumps, load_scene, parse_scene, read_document, save_scene

__all__ = [
    "CompiledScene",
    "CompiledObject",
    "bake",
    "bake_batch",
    "build_track",
    "compile_scene",
    "dump",
    "dumps",
    "load_scene",
    "parse_scene",
    "read_document",
    "save_scene",
    "schema",
    "to_csv",
    "to_json",
]
