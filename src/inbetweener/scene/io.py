"""The scene file's I/O: JSON or YAML in, a compiled scene out; a scene model back to a file.

Reading is parse -> model (every type and field checked, errors located as
``scene.json: objects[0].tracks.y.keys[1].ease: <what was expected>``) -> channels.  Writing is the
mirror: ``dump(scene)`` is the document as the user wrote it (defaults left out, values in their
own form), and ``save_scene`` writes it atomically as JSON or YAML by the file's suffix.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..errors import InputError
from ..fileio import YAML_SUFFIXES, read_document
from ..model.parse import parse_scene
from .compile import CompiledScene, compile_scene


def load_scene(source: str | Path | Mapping | Any, base: str | Path | None = None) -> CompiledScene:
    """Load a scene from a scene file (JSON or YAML), an already-parsed mapping or a scene model;
    asset paths are relative to ``base`` (default: the file's folder, or the working folder for a
    mapping or model).  Files of other tools (glTF) are read by :func:`inbetweener.load_scene`."""
    from ..model import Scene as SceneModel

    if isinstance(source, SceneModel):
        model, name, base = source, None, base or "."
    elif isinstance(source, Mapping):
        model, name, base = parse_scene(dict(source)), None, base or "."
    else:
        name = str(source)
        model, base = parse_scene(read_document(source), name), base or str(Path(name).parent)
    try:
        return compile_scene(model, base, name)
    except InputError as e:
        raise e.at(file=name) from None


def dump(scene) -> dict:
    """The scene file's document of a scene (a model or a compiled scene): values as written."""
    model = getattr(scene, "model", scene)
    if model is None:
        raise InputError("this scene was not compiled from a model, so it has no document to write")
    return model.dump()


def document_objects(doc: dict):
    """Every object of a scene document, its children after it, in the order ``compile_scene``
    compiles them."""
    for o in doc.get("objects", []):
        yield o
        yield from document_objects({"objects": o.get("children", [])})


def dumps(scene, fmt: str = "json") -> str:
    """The text of the scene file: JSON with two-space indents, or YAML, ending in a newline."""
    doc = dump(scene)
    if fmt == "yaml":
        import yaml

        return yaml.safe_dump(doc, sort_keys=False, allow_unicode=True, width=120)
    return _json(doc, "") + "\n"


def _json(node, indent: str) -> str:
    """JSON with two-space indents, where a list of numbers (a key value, a point, a whole outline's
    points) and a small key object stay on one line, as people write them."""
    inner = indent + "  "
    if isinstance(node, dict) and node:
        if _flat(node) and len(node) <= 6:
            return json.dumps(node, ensure_ascii=False, separators=(", ", ": "))
        return (
            "{\n"
            + ",\n".join(f"{inner}{json.dumps(k, ensure_ascii=False)}: {_json(v, inner)}" for k, v in node.items())
            + f"\n{indent}}}"
        )
    if isinstance(node, list) and node:
        if all(_flat(v) and not isinstance(v, dict) for v in node):
            return json.dumps(node, ensure_ascii=False, separators=(", ", ": "))
        return "[\n" + ",\n".join(inner + _json(v, inner) for v in node) + f"\n{indent}]"
    return json.dumps(node, ensure_ascii=False)


def _flat(node) -> bool:
    """A scalar, or a list / object of scalars and lists of numbers."""
    if isinstance(node, dict):
        return all(not isinstance(v, dict) and _flat(v) for v in node.values())
    if isinstance(node, list):
        return all(not isinstance(v, (dict, list)) or (isinstance(v, list) and _flat(v)) for v in node)
    return True


def save_scene(scene, path: str | Path) -> None:
    """Write ``scene`` to ``path`` atomically, as YAML for ``.yaml``/``.yml`` and JSON otherwise."""
    from ..fileio import write_atomic

    write_atomic(path, dumps(scene, "yaml" if Path(path).suffix.lower() in YAML_SUFFIXES else "json"), durable=True)
