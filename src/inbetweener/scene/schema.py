"""The JSON Schema of scene files, shipped as package data."""

from __future__ import annotations

import json
from functools import cache
from importlib import resources


@cache
def schema() -> dict:
    """The scene-file JSON Schema (draft 2020-12) as a dict."""
    return json.loads(resources.files(__package__).joinpath("scene.schema.json").read_text(encoding="utf-8"))
