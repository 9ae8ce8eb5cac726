"""The scene file's JSON Schema: generated from the model (:mod:`inbetweener.model.schema`) and
shipped as ``scene.schema.json`` for editors and other tools (a test keeps the two the same)."""

from __future__ import annotations

from importlib import resources

SHIPPED = "scene.schema.json"


def schema() -> dict:
    """The scene-file JSON Schema (draft 2020-12), with every registered interpolation mode."""
    from ..model.schema import json_schema

    return json_schema()


def shipped_schema_text() -> str:
    """The text of the schema file shipped in the package."""
    return resources.files(__package__).joinpath(SHIPPED).read_text(encoding="utf-8")
