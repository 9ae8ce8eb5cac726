"""A parsed scene file (a JSON document) as the scene model, or the first thing wrong with it, located."""

from __future__ import annotations

from typing import Any

from ..errors import InputError


def parse_scene(doc: Any, file: str | None = None):
    """A document (a parsed scene file) as a :class:`inbetweener.model.Scene`, or a located error."""
    from .messages import first_error
    from .scene import Scene as SceneModel

    try:
        return SceneModel.model_validate(doc)
    except InputError as e:
        raise e.at(file=file) from None
    except ValueError as e:  # pydantic's ValidationError
        raise first_error(e, file) from None
