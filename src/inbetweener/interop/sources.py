"""Scene sources: scene files, and the files other tools wrote (glTF), told apart by their content.

:func:`load_scene` is what every command and :func:`inbetweener.load_scene` read a scene with: a
scene file (JSON or YAML), a glTF file (``.gltf`` / ``.glb``, or any file whose bytes are one), a
parsed mapping or a scene model.  The scene layer itself reads scene files only; the formats of
other tools come in here, above it.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..errors import InputError
from .gltf import SUFFIXES as GLTF_SUFFIXES


def kind_of_file(path: str | Path) -> str:
    """``gltf`` or ``scene``: a glTF by its suffix or a binary glTF's magic bytes; else a scene file."""
    p = Path(path)
    if p.suffix.lower() in GLTF_SUFFIXES:
        return "gltf"
    try:
        with open(p, "rb") as f:
            head = f.read(4)
    except OSError:
        return "scene"  # the scene reader says what is wrong with the path
    return "gltf" if head == b"glTF" else "scene"


def load_scene(source: str | Path | Mapping | Any, base: str | Path | None = None):
    """A compiled scene from a file (a scene file or a glTF file: all its animations), a mapping or a
    model; asset paths relative to ``base`` (default: the file's folder)."""
    from ..scene.io import load_scene as load_scene_file

    if isinstance(source, (str, Path)) and kind_of_file(source) == "gltf":
        from ..scene.compile import compile_scene
        from .gltf import import_gltf

        name = str(source)
        model = import_gltf(source).model
        try:
            return compile_scene(model, base or Path(name).parent, name)
        except InputError as e:
            raise e.at(file=name) from None
    return load_scene_file(source, base)
