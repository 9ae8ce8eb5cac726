"""pydantic's validation errors as our one-line errors: ``json.path: what was expected``."""

from __future__ import annotations

from typing import Any

from ..errors import InputError
from ..values import kind_of

_MAX_SHOWN = 60  # characters of a user's value quoted back in a message


def location(loc: tuple) -> str:
    """``("objects", 0, "tracks", "x", "~value", "keys", 1, "t")`` -> ``objects[0].tracks.x.keys[1].t``
    (the ``~`` elements are the tags of our unions, not part of the document)."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        elif isinstance(part, str) and part.startswith("~"):
            continue
        else:
            out += f".{part}" if out else str(part)
    return out


def shown(x: Any) -> str:
    """A user's value as quoted in a message, cut short."""
    text = repr(x)
    return text if len(text) <= _MAX_SHOWN else text[: _MAX_SHOWN - 3] + "..."


_EXPECTED = {
    "string_type": "a string",
    "bool_type": "true or false",
    "list_type": "a list",
    "dict_type": "an object",
    "model_type": "an object",
    "model_attributes_type": "an object",
    "int_type": "a whole number",
    "float_type": "a number",
    "tuple_type": "a list",
}


def _message(err: dict) -> tuple[str, str]:
    """(message, path under the error's location) for one pydantic error."""
    kind, ctx, value = err["type"], err.get("ctx") or {}, err.get("input")
    if isinstance(ctx.get("error"), InputError):
        e = ctx["error"]
        return e.message, e.path
    if kind == "missing":
        name, where = err["loc"][-1], value if isinstance(value, dict) else {}
        if "kind" in where:  # a field that this kind of shape needs
            return f"a {where['kind']} shape needs {name!r}", ""
        return f"missing field {name!r}", ""
    if kind in _EXPECTED:
        return f"expected {_EXPECTED[kind]}, got {kind_of(value)}", ""
    if kind in ("literal_error", "enum"):
        return f"unknown value {shown(value)}; expected one of {ctx.get('expected', '')}", ""
    if kind in ("too_short", "too_long"):
        if kind == "too_short" and ctx.get("min_length") == 1:
            return "expected a non-empty list", ""
        n = ctx.get("min_length") if kind == "too_short" else ctx.get("max_length")
        fixed = _fixed(err) if isinstance(value, list) and err["loc"] else None
        if fixed:
            return f"expected a list of {fixed} numbers, got {len(value)}", ""
        return (
            f"expected {'at least' if kind == 'too_short' else 'at most'} {n} items, got {ctx.get('actual_length')}",
            "",
        )
    if kind == "track_type":
        return (
            f"unknown track type {shown(value.get('type') if isinstance(value, dict) else value)}; expected "
            "'orientation', 'shape' or 'image-morph'",
            "type",
        )
    if kind == "value_error":
        return str(ctx.get("error", err["msg"])), ""
    return err["msg"], ""


def first_error(e: Exception, file: str | None = None) -> InputError:
    """The first of a ValidationError's errors (they come in document order) as an InputError."""
    from pydantic import ValidationError

    if isinstance(e, InputError):
        return e.at(file=file)
    if not isinstance(e, ValidationError):
        return InputError(str(e), file=file)
    err = e.errors(include_url=False)[0]
    message, sub = _message(err)
    path = location(err["loc"])
    if sub:
        path = f"{path}{'' if sub.startswith('[') or not path else '.'}{sub}"
    return InputError(message, path, file)


def _fixed(err: dict) -> int | None:
    """The length of a fixed-length list (a 3-vector, a quaternion) whose length was wrong."""
    from ..values import FIXED_LENGTHS

    return FIXED_LENGTHS.get(str(err["loc"][-1]))
