"""The scene file's JSON Schema (draft 2020-12), generated from the model: it cannot drift from
the loader, since both are the same types; shipped as ``scene.schema.json`` beside this module."""

from __future__ import annotations

import json
from importlib import resources

from ..values import ARRAY_MARK, NUMBER_ARRAY_SCHEMA


def json_schema() -> dict:
    """The schema as a dict; registered interpolation modes and their fields are included."""
    from pydantic.json_schema import models_json_schema

    from .scene import Scene
    from .shapes import SHAPES, AnyShape

    schema = Scene.model_json_schema(by_alias=True, ref_template="#/$defs/{model}")
    defs = schema.setdefault("$defs", {})
    defs["NumberArray"] = NUMBER_ARRAY_SCHEMA
    # the shape kinds registered now, each its own definition, one of them per shape field
    refs, kinds = models_json_schema(
        [(cls, "validation") for cls in SHAPES.values()], by_alias=True, ref_template="#/$defs/{model}"
    )
    defs.update(kinds.get("$defs", {}))
    shape = {"oneOf": [refs[(cls, "validation")] for cls in SHAPES.values()]}
    schema = _resolve(schema, {AnyShape.MARK["x-inbetweener"]: shape})
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": "https://inbetweener.dev/scene-1.schema.json",
        "title": "inbetweener scene (version 1)",
        **{k: v for k, v in schema.items() if k != "title"},
    }


SHIPPED = "scene.schema.json"  # beside this module, for editors and other tools (a test keeps it equal to json_schema)


def shipped_schema_text() -> str:
    """The text of the schema file shipped in the package."""
    return resources.files(__package__).joinpath(SHIPPED).read_text(encoding="utf-8")


def schema_text() -> str:
    """The schema as the shipped file holds it (sorted keys, two-space indent, a final newline)."""
    return json.dumps(json_schema(), indent=2, sort_keys=True, ensure_ascii=False) + "\n"


def _resolve(node, marks: dict):
    """The schema with its markers replaced: a nested list of numbers by a reference to its definition
    (which refers to itself), a shape by the registered kinds (``marks``)."""
    ((mark, name),) = ARRAY_MARK.items()
    if isinstance(node, dict) and node.get(mark) == name:  # pydantic may have added a title beside it
        return {**{k: v for k, v in node.items() if k != mark}, "$ref": f"#/$defs/{name}"}
    if isinstance(node, dict) and node.get(mark) in marks:
        return {**{k: v for k, v in node.items() if k != mark}, **marks[node[mark]]}
    if isinstance(node, dict):
        return {k: _resolve(v, marks) for k, v in node.items()}
    if isinstance(node, list):
        return [_resolve(v, marks) for v in node]
    return node
